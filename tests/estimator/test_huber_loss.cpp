// The Huber loss (estimator/train/huber_loss.h): its values, the surrogate targets whose
// squared-error gradient is its gradient, and training with it for SET and the MLP.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "common/config_reader.h"
#include "estimator/train/huber_loss.h"
#include "estimator/train/train_mlp.h"
#include "estimator/train/train_set.h"
#include "synthetic_data.h"

namespace fs = std::filesystem;
using namespace set;

namespace {

double huber_of(const std::vector<float>& pred, const std::vector<float>& target, double delta) {
  std::vector<float> surrogate(pred.size());
  return huber_surrogate(pred.data(), target.data(), pred.size(), delta, surrogate.data());
}

fs::path temp_weights(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("set_est_huber_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

TrainConfig tiny(const std::string& model, double delta) {
  TrainConfig c = test::tiny_train_config(model);
  c.steps = 300;
  c.batch_size = 32;
  c.warmup_steps = 20;
  c.eval_every = 50;
  c.huber_delta = delta;
  return c;
}

}  // namespace

TEST(HuberLoss, SquaredNearZeroLinearBeyondAndTheSurrogateGivesItsGradient) {
  const std::vector<float> pred{0.1f, -0.2f, 3.0f, -4.0f, 0.5f}, target{0.0f, 0.0f, 0.0f, 0.0f, 0.5f};
  const double delta = 0.5;
  std::vector<float> surrogate(pred.size());
  const double loss = huber_surrogate(pred.data(), target.data(), pred.size(), delta, surrogate.data());
  EXPECT_NEAR(loss, 0.01 + 0.04 + (2 * 0.5 * 3 - 0.25) + (2 * 0.5 * 4 - 0.25) + 0, 1e-6);
  EXPECT_EQ(surrogate[0], target[0]) << "inside δ the surrogate is the target: the squared error";
  EXPECT_FLOAT_EQ(surrogate[2], 2.5f) << "beyond δ the pull is capped: pred - δ";
  EXPECT_FLOAT_EQ(surrogate[3], -3.5f);
  // d(loss)/d(pred_i) by central differences against the squared error's gradient at the surrogate.
  for (size_t i = 0; i < pred.size(); ++i) {
    std::vector<float> up = pred, down = pred;
    const float h = 1e-3f;
    up[i] += h;
    down[i] -= h;
    const double numeric = (huber_of(up, target, delta) - huber_of(down, target, delta)) / (2.0 * h);
    EXPECT_NEAR(numeric, 2.0 * (pred[i] - surrogate[i]), 2e-3) << "element " << i;
  }
}

TEST(HuberLoss, ADeltaAboveEveryErrorTrainsTheSquaredErrorsBitsAndASmallOneStillLearns) {
  const Dataset data = test::synthetic_dataset(30, 60, 1);
  for (const std::string model : {"mlp", "set"}) {
    const auto train = [&](double delta) {
      return model == "set" ? train_set(data, tiny(model, delta), temp_weights(model + ".safetensors").string())
                            : train_mlp(data, tiny(model, delta), temp_weights(model + ".safetensors").string());
    };
    const TrainResult squared = train(0), wide = train(1e4), narrow = train(0.05);
    EXPECT_EQ(wide.best_params, squared.best_params) << model << ": no error reaches δ, so the gradient is the same";
    EXPECT_NE(narrow.best_params, squared.best_params) << model;
    // Its validation loss is the Huber loss too, linear in most errors at this δ: halved means learned.
    EXPECT_LT(narrow.best_val_loss, narrow.initial_val_loss / 2) << model;
  }
}

TEST(HuberLoss, TheConfigKeyIsOptionalCheckedAndRecorded) {
  TrainConfig c = test::tiny_train_config("set");
  nlohmann::json j = c.to_json();
  for (const char* k : {"model", "obs_dim", "priv_dim"}) j["architecture"].erase(k);  // written, not read
  EXPECT_FALSE(j.contains("huber_delta")) << "the squared error writes no key";
  EXPECT_EQ(parse_train_config(j, "t.json").huber_delta, 0.0);
  j["huber_delta"] = 0.3;
  EXPECT_EQ(parse_train_config(j, "t.json").huber_delta, 0.3);
  c.huber_delta = 0.3;
  EXPECT_EQ(c.to_json()["huber_delta"], 0.3);
  j["huber_delta"] = -1;
  EXPECT_THROW(parse_train_config(j, "t.json"), ConfigError);
}

TEST(HuberLoss, ReportsNameTheLossTheRunMinimizes) {
  EXPECT_EQ(training_loss_name(0), "normalized MSE");
  EXPECT_EQ(training_loss_name(0.1), "normalized Huber loss (δ 0.1)");
  EXPECT_EQ(training_loss_name(0.3), "normalized Huber loss (δ 0.3)");
}
