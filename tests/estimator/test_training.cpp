// The shared training loop on SET: it learns a synthetic estimation task, is reproducible for any
// thread count, and its config file is checked key by key. Plus AdamW and the schedule.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/config_reader.h"
#include "estimator/set/set_inference.h"
#include "estimator/nn/adamw.h"
#include "estimator/train/train_set.h"
#include "synthetic_data.h"
#include "tests/common/csv_file.h"
#include "tests/common/error_text.h"

namespace fs = std::filesystem;
using namespace set;

namespace {

TrainConfig tiny_set_config() {
  TrainConfig c = test::tiny_train_config("set");
  c.set.dropout = 0.0;
  c.steps = 1000;
  c.batch_size = 32;
  c.threads = 2;
  c.warmup_steps = 30;
  c.adamw.weight_decay = 0.01;
  c.eval_every = 50;
  c.val_windows = 400;
  return c;
}

// What parse_train_config says of a bad config ("" when it takes it).
std::string error_of(const nlohmann::json& bad) {
  return test::error_text<ConfigError>([&] { parse_train_config(bad, "t.json"); }, "");
}

// tiny_set_config shortened to `steps` (warm-up and validation interval with it), with dropout and
// feedback noise 0.1 and the given unroll: the unrolled-training tests' config.
TrainConfig tiny_unrolled_config(int steps, int warmup_steps, int eval_every, UnrollConfig unroll) {
  TrainConfig c = tiny_set_config();
  c.steps = steps;
  c.warmup_steps = warmup_steps;
  c.eval_every = eval_every;
  c.set.dropout = 0.1;
  c.feedback_noise_std = 0.1;
  c.unroll = unroll;
  return c;
}

fs::path temp_file(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("set_est_train_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

}  // namespace

TEST(TrainSet, LowersValidationLossByALargeFactorAndBeatsTheMean) {
  Dataset data = test::synthetic_dataset(30, 60, 1);
  const auto out = temp_file("set.safetensors");
  int callbacks = 0;
  TrainResult r = train_set(data, tiny_set_config(), out.string(), [&](const TrainProgress&) { ++callbacks; });
  EXPECT_EQ(callbacks, 1000);
  EXPECT_LT(r.best_val_loss, r.initial_val_loss / 10) << "initial " << r.initial_val_loss << " best " << r.best_val_loss;
  EXPECT_LT(r.best_val_loss, r.mean_predictor_val_loss / 10) << "mean predictor " << r.mean_predictor_val_loss;
  EXPECT_GT(r.best_step, 0);
  // The checkpoint is the best one and loads as an estimator.
  SetModelFile m = load_set_model(out);
  EXPECT_EQ(m.params, r.best_params);
  EXPECT_EQ(m.config.context, 4);
  EXPECT_NE(read_safetensors(out).meta("training").find("best_step"), std::string::npos);
  EXPECT_NO_THROW(SetEstimator::load(out));
  // Splits are disjoint by episode and normalization is from training episodes.
  EXPECT_EQ(r.split.train.size() + r.split.val.size() + r.split.test.size(), 30u);
  EXPECT_EQ(r.normalization.priv_mean, compute_normalization(data, r.split.train).priv_mean);
  write_loss_curve_csv(temp_file("curve.csv").string(), r);
  EXPECT_GT(fs::file_size(temp_file("curve.csv")), 300u * 10);
}

TEST(TrainSet, SameWeightsForOneOrTwoThreadsWithDropoutAndFeedbackNoise) {
  Dataset data = test::synthetic_dataset(10, 30, 2);
  TrainConfig c = tiny_set_config();
  c.steps = 15;
  c.eval_every = 5;
  c.set.dropout = 0.1;
  c.feedback_noise_std = 0.1;
  c.threads = 1;
  TrainResult one = train_set(data, c, "", nullptr);
  c.threads = 2;
  TrainResult two = train_set(data, c, "", nullptr);
  ASSERT_EQ(one.curve.size(), two.curve.size());
  for (size_t i = 0; i < one.curve.size(); ++i) EXPECT_EQ(one.curve[i].train_loss, two.curve[i].train_loss);
  EXPECT_EQ(one.best_params, two.best_params);
  c.seed = 2;  // and the seed matters
  TrainResult other = train_set(data, c, "", nullptr);
  EXPECT_NE(other.best_params, two.best_params);
}

// drop_command_inputs (the leak check): the trained SET's output does not move with o's cmd inputs,
// and does with the others.
TEST(TrainSet, WithoutCommandInputsTheModelIgnoresThem) {
  Dataset data = test::synthetic_dataset(10, 30, 3);
  TrainConfig c = tiny_set_config();
  c.steps = 20;
  c.eval_every = 10;
  c.drop_command_inputs = true;
  const auto out = temp_file("set-nocmd.safetensors");
  train_set(data, c, out.string(), nullptr);
  auto run = [&](int k, double delta) {
    auto est = SetEstimator::load(out);
    Privileged last;
    for (int64_t r = 0; r < 8; ++r) {
      Observation o;
      for (int j = 0; j < kObsDim; ++j) o.values[j] = data.obs_row(r)[j];
      if (k >= 0) o.values[k] += delta;
      last = est->update(o, ImuExtension{});
    }
    return last.as_array();
  };
  const auto base = run(-1, 0);
  for (int k = Observation::kCmd; k < kObsDim; ++k) EXPECT_EQ(run(k, 3.0), base) << "cmd input " << k;
  EXPECT_NE(run(Observation::kQ, 3.0), base) << "the joint positions still count";
  EXPECT_EQ(nlohmann::json::parse(read_safetensors(out).meta("normalization")).at("ignored_obs").size(), 5u);
}

// Unrolled training: the same weights for any thread count, the gradient setting and the unroll
// matter, and the validation loss falls.
TEST(TrainSet, UnrolledTrainingIsReproducibleAndLearns) {
  Dataset data = test::synthetic_dataset(10, 30, 4);
  TrainConfig c = tiny_unrolled_config(200, 10, 50, {2, true});
  c.threads = 1;
  TrainResult one = train_set(data, c, "", nullptr);
  c.threads = 2;
  TrainResult two = train_set(data, c, "", nullptr);
  EXPECT_EQ(one.best_params, two.best_params);
  EXPECT_LT(two.best_val_loss, two.initial_val_loss / 2);
  c.unroll.gradient = false;
  TrainResult detached = train_set(data, c, "", nullptr);
  EXPECT_NE(detached.best_params, two.best_params);
  EXPECT_LT(detached.best_val_loss, detached.initial_val_loss / 2);
  c.unroll = {};
  EXPECT_NE(train_set(data, c, "", nullptr).best_params, detached.best_params);
}

// The ablation without fed-back o': trains, and the weight file says so and loads as an estimator.
TEST(TrainSet, WithoutFeedbackTrainsOnOTokensAndTheFileSaysSo) {
  Dataset data = test::synthetic_dataset(10, 30, 5);
  TrainConfig c = tiny_set_config();
  c.steps = 200;
  c.warmup_steps = 10;
  c.eval_every = 50;
  c.set.feedback = false;
  const auto out = temp_file("set-nofeedback.safetensors");
  TrainResult r = train_set(data, c, out.string(), nullptr);
  EXPECT_LT(r.best_val_loss, r.initial_val_loss / 2);
  EXPECT_EQ(r.best_params.size(), make_set_layout(c.set).params.total());
  const SetModelFile m = load_set_model(out);
  EXPECT_FALSE(m.config.feedback);
  EXPECT_EQ(m.params, r.best_params);
  EXPECT_NO_THROW(SetEstimator::load(out));
}

// Stop after N steps with the state written, resume to 2N: the same bits as 2N steps in one go.
TEST(TrainSet, AResumedRunEndsWithTheSameBitsAsAnUninterruptedOne) {
  Dataset data = test::synthetic_dataset(10, 30, 6);
  TrainConfig c = tiny_unrolled_config(24, 4, 5, {1, true});
  const auto whole_out = temp_file("whole.safetensors"), resumed_out = temp_file("resumed.safetensors");
  const auto state = temp_file("resumed.state");
  fs::remove(state);
  const TrainResult whole = train_set(data, c, whole_out.string(), nullptr);
  TrainControl first;
  first.state_path = state.string();
  int polls = 0;
  first.stop = [&] { return ++polls == 12; };
  const TrainResult half = train_set(data, c, resumed_out.string(), nullptr, first);
  EXPECT_TRUE(half.stopped);
  EXPECT_EQ(half.steps_done, 12);
  ASSERT_TRUE(fs::exists(state));
  TrainControl second;
  second.state_path = state.string();
  second.resume = true;
  second.state_every_steps = 5;
  const TrainResult resumed = train_set(data, c, resumed_out.string(), nullptr, second);
  EXPECT_FALSE(resumed.stopped);
  EXPECT_EQ(resumed.steps_done, 24);
  EXPECT_EQ(resumed.best_params, whole.best_params);
  EXPECT_EQ(resumed.best_step, whole.best_step);
  ASSERT_EQ(resumed.curve.size(), whole.curve.size());
  for (size_t i = 0; i < whole.curve.size(); ++i) {
    EXPECT_EQ(resumed.curve[i].train_loss, whole.curve[i].train_loss) << "step " << i + 1;
    EXPECT_EQ(resumed.curve[i].val_loss, whole.curve[i].val_loss) << "step " << i + 1;
    EXPECT_EQ(resumed.curve[i].grad_norm, whole.curve[i].grad_norm) << "step " << i + 1;
  }
  EXPECT_EQ(load_set_model(resumed_out).params, load_set_model(whole_out).params);
  // The state of step 20 (every 5 steps) resumes too, and a state is refused for another config.
  const TrainResult again = train_set(data, c, "", nullptr, second);
  EXPECT_EQ(again.best_params, whole.best_params);
  c.seed = 9;
  EXPECT_THROW(train_set(data, c, "", nullptr, second), std::invalid_argument);
  second.state_path = temp_file("missing.state").string();
  EXPECT_THROW(train_set(data, c, "", nullptr, second), std::invalid_argument);
}

// The plateau stop ends the run after `patience` validations without a large enough improvement;
// the validation curve has a row per validation.
TEST(TrainSet, PlateauStopEndsTheRunAndTheValidationCurveHasARowPerValidation) {
  Dataset data = test::synthetic_dataset(10, 30, 7);
  TrainConfig c = tiny_set_config();
  c.steps = 60;
  c.eval_every = 5;
  c.stop = {2, 1e6};  // no validation counts as an improvement
  TrainResult r = train_set(data, c, "", nullptr);
  EXPECT_TRUE(r.plateaued);
  EXPECT_EQ(r.steps_done, 10);
  EXPECT_EQ(r.curve.size(), 10u);
  c.stop = {1000, 0.0};
  r = train_set(data, c, "", nullptr);
  EXPECT_FALSE(r.plateaued);
  EXPECT_EQ(r.steps_done, 60);
  const auto csv = temp_file("validation.csv");
  write_validation_curve_csv(csv.string(), r);
  const test::CsvFile curve = test::read_csv_file(csv);
  EXPECT_EQ(curve.header, "step,val_loss,best_val_loss,train_loss,learning_rate,seconds");
  EXPECT_EQ(curve.rows, 12);
}

TEST(TrainConfig, UnrollAndFeedbackKeysAreOptionalAndChecked) {
  const fs::path root = SET_SOURCE_ROOT;
  const TrainConfig shipped = read_train_config(root / "configs/training/set.json");
  EXPECT_EQ(shipped.unroll.steps, 0);
  EXPECT_TRUE(shipped.set.feedback);
  EXPECT_FALSE(shipped.to_json().contains("unroll")) << "absent keys stay absent: the weight metadata is unchanged";
  EXPECT_FALSE(shipped.to_json()["architecture"].contains("feedback"));
  EXPECT_GT(read_train_config(root / "configs/training/set-unroll.json").unroll.steps, 0);
  EXPECT_FALSE(read_train_config(root / "configs/training/set-nofeedback.json").set.feedback);
  nlohmann::json j = shipped.to_json();
  for (const char* k : {"model", "obs_dim", "priv_dim"}) j["architecture"].erase(k);
  j["unroll"] = {{"steps", 3}, {"gradient", true}};
  TrainConfig c = parse_train_config(j, "u.json");
  EXPECT_EQ(c.unroll.steps, 3);
  EXPECT_TRUE(c.unroll.gradient);
  EXPECT_EQ(c.to_json()["unroll"], j["unroll"]);
  nlohmann::json zero = j;
  zero["unroll"]["steps"] = 0;
  EXPECT_NE(error_of(zero).find("unroll.steps"), std::string::npos) << error_of(zero);
  nlohmann::json typo = j;
  typo["unroll"]["gradients"] = true;
  EXPECT_NE(error_of(typo).find("gradients"), std::string::npos);
  nlohmann::json no_feedback = j;
  no_feedback["architecture"]["feedback"] = false;
  EXPECT_NE(error_of(no_feedback).find("unroll"), std::string::npos);
  no_feedback.erase("unroll");
  EXPECT_FALSE(parse_train_config(no_feedback, "f.json").set.feedback);
  EXPECT_EQ(parse_train_config(no_feedback, "f.json").to_json()["architecture"]["feedback"], false);
  nlohmann::json mlp = read_train_config(root / "configs/training/mlp.json").to_json();
  for (const char* k : {"model", "obs_dim", "priv_dim"}) mlp["architecture"].erase(k);
  mlp["unroll"] = {{"steps", 1}, {"gradient", false}};
  EXPECT_NE(error_of(mlp).find("unroll"), std::string::npos);
  nlohmann::json stop = j;
  stop["stop"] = {{"patience", 4}, {"min_delta", 0.001}};
  EXPECT_EQ(parse_train_config(stop, "s.json").stop.patience, 4);
  EXPECT_EQ(parse_train_config(stop, "s.json").to_json()["stop"], stop["stop"]);
  EXPECT_FALSE(shipped.to_json().contains("stop"));
  stop["stop"]["patience"] = 0;
  EXPECT_NE(error_of(stop).find("stop.patience"), std::string::npos);
}

TEST(TrainConfig, ShippedConfigsParseAndBadKeysNameFileAndKey) {
  const fs::path root = SET_SOURCE_ROOT;
  TrainConfig set = read_train_config(root / "configs/training/set.json");
  EXPECT_EQ(set.model, "set");
  EXPECT_EQ(set.set.blocks, 6);
  EXPECT_EQ(set.set.context, 20);
  EXPECT_EQ(read_train_config(root / "configs/training/set-tf.json").feedback_noise_std, 0.0);
  const MlpConfig mlp = read_train_config(root / "configs/training/mlp.json").mlp;
  EXPECT_EQ(mlp.layers, 3) << "the paper's";
  EXPECT_TRUE(mlp.history == 1 || mlp.history == 5 || mlp.history == 10 || mlp.history == 20) << "a cell of the sweep";
  EXPECT_TRUE(mlp.width == 128 || mlp.width == 256 || mlp.width == 512) << "a cell of the sweep";

  nlohmann::json j = set.to_json();
  j["architecture"].erase("model");
  j["architecture"].erase("obs_dim");
  j["architecture"].erase("priv_dim");
  EXPECT_EQ(parse_train_config(j, "x.json").to_json(), set.to_json());  // to_json and parse agree
  nlohmann::json typo = j;
  typo["learning_rat"] = 1e-3;
  EXPECT_NE(error_of(typo).find("learning_rat"), std::string::npos);
  nlohmann::json range = j;
  range["batch_size"] = 0;
  EXPECT_NE(error_of(range).find("batch_size"), std::string::npos);
  nlohmann::json heads = j;
  heads["architecture"]["heads"] = 5;
  EXPECT_NE(error_of(heads).find("heads"), std::string::npos);
  nlohmann::json arch = j;
  arch["architecture"]["width"] = 3;
  EXPECT_NE(error_of(arch).find("architecture.width"), std::string::npos);
  nlohmann::json missing = j;
  missing.erase("seed");
  EXPECT_NE(error_of(missing).find("t.json"), std::string::npos);
}

TEST(AdamW, DecaysOnlyMarkedTensorsAndMovesAgainstTheGradient) {
  ParamList list;
  list.add("w", {2}, true);
  list.add("b", {2}, false);
  AdamW opt(list, {0.9, 0.999, 1e-8, 0.5});
  std::vector<float> p = {1.f, 1.f, 1.f, 1.f}, g = {0.f, 1.f, 0.f, -1.f};
  opt.step(p.data(), g.data(), 0.1);
  EXPECT_FLOAT_EQ(p[0], 1.f * (1 - 0.1 * 0.5));  // decay only
  EXPECT_NEAR(p[1], 0.95f - 0.1f, 1e-5);         // decay and a unit Adam step
  EXPECT_FLOAT_EQ(p[2], 1.f);                    // no decay, no gradient
  EXPECT_NEAR(p[3], 1.1f, 1e-5);
}

TEST(Schedule, WarmsUpLinearlyThenFollowsACosineToTheFloor) {
  EXPECT_DOUBLE_EQ(warmup_cosine_lr(0, 10, 110, 1.0, 0.1), 0.1);
  EXPECT_DOUBLE_EQ(warmup_cosine_lr(9, 10, 110, 1.0, 0.1), 1.0);
  EXPECT_NEAR(warmup_cosine_lr(60, 10, 110, 1.0, 0.1), 0.55, 1e-12);
  EXPECT_NEAR(warmup_cosine_lr(110, 10, 110, 1.0, 0.1), 0.1, 1e-12);
  std::vector<float> g = {3.f, 4.f};
  EXPECT_DOUBLE_EQ(clip_global_norm(g.data(), 2, 1.0), 5.0);
  EXPECT_NEAR(g[0], 0.6f, 1e-6);
  EXPECT_NEAR(g[1], 0.8f, 1e-6);
}
