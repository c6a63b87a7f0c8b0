// The MLP baseline: backward against finite differences, inference equals the training forward
// pass (including the padded start of an episode), and it learns the synthetic task.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/estimator/test_normalization.h"
#include "estimator/mlp/mlp_inference.h"
#include "estimator/train/train_mlp.h"
#include "malloc_counter.h"
#include "synthetic_data.h"

using namespace set;

namespace {

MlpModelFile random_mlp(int history, int width, uint64_t seed) {
  MlpModelFile m;
  m.config.history = history;
  m.config.width = width;
  m.params = init_mlp_params(m.config, seed);
  m.normalization = test::test_normalization(0, 1, {0.25f, 0, 0, 0}, {0.1f, 1, 1, 1});
  return m;
}

}  // namespace

TEST(MlpBackward, MatchesFiniteDifferencesForEveryTensor) {
  for (double dropout : {0.0, 0.3}) {
    MlpConfig c;
    c.history = 2;
    c.width = 12;
    c.layers = 3;
    MlpLayout L = make_mlp_layout(c);
    Rng rng(4);
    std::vector<double> w, x, y;
    for (size_t i = 0; i < L.params.total(); ++i) w.push_back(0.3 * rng.normal());
    const int B = 5;
    for (int i = 0; i < B * c.input_dim(); ++i) x.push_back(rng.normal());
    for (int i = 0; i < B * c.priv_dim; ++i) y.push_back(rng.normal());
    MlpCache<double> cache;
    mlp_forward(c, L, w.data(), B, x.data(), y.data(), dropout, 7, cache);
    std::vector<double> g(w.size(), 0.0);
    mlp_backward(c, L, w.data(), B, x.data(), y.data(), cache, 1.0, g.data());
    for (const auto& t : L.params.tensors()) {
      double diff2 = 0, norm = 0;
      for (size_t i = t.offset; i < t.offset + t.count; ++i) {
        const double saved = w[i];
        MlpCache<double> c2;
        w[i] = saved + 1e-6;
        double up = mlp_forward(c, L, w.data(), B, x.data(), y.data(), dropout, 7, c2);
        w[i] = saved - 1e-6;
        double down = mlp_forward(c, L, w.data(), B, x.data(), y.data(), dropout, 7, c2);
        w[i] = saved;
        double fd = (up - down) / 2e-6;
        diff2 += (fd - g[i]) * (fd - g[i]);
        norm += g[i] * g[i];
      }
      EXPECT_GT(norm, 0.0) << t.name;
      EXPECT_LT(std::sqrt(diff2 / norm), 1e-6) << t.name << " dropout " << dropout;
    }
  }
}

TEST(MlpInference, EqualsTrainingForwardWithTheEpisodeStartPadded) {
  MlpModelFile m = random_mlp(3, 32, 1);
  MlpEstimator est(m);
  MlpLayout L = make_mlp_layout(m.config);
  Rng rng(8);
  std::vector<std::vector<float>> obs;
  for (int t = 0; t < 7; ++t) {
    obs.emplace_back(kObsDim);
    for (float& v : obs.back()) v = static_cast<float>(rng.normal());
    float out[kPrivDim];
    est.update_normalized(obs.back().data(), out);
    std::vector<float> input;
    for (int s = t - 2; s <= t; ++s) input.insert(input.end(), obs[std::max(s, 0)].begin(), obs[std::max(s, 0)].end());
    MlpCache<float> cache;
    mlp_forward<float>(m.config, L, m.params.data(), 1, input.data(), nullptr, 0.0, 0, cache);
    for (int k = 0; k < kPrivDim; ++k) EXPECT_NEAR(out[k], cache.pred(0, k), 1e-5) << "tick " << t;
  }
}

TEST(MlpInference, AllocatesNothingPerTickAndRoundTripsThroughItsWeightFile) {
  auto dir = std::filesystem::temp_directory_path() / ("set_est_mlp_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  MlpModelFile m = random_mlp(5, 256, 2);
  save_mlp_model(dir / "mlp.safetensors", m);
  auto est = MlpEstimator::load(dir / "mlp.safetensors", "mlp:all");
  MlpEstimator direct(m);
  Observation o;
  ImuExtension imu;
  size_t allocations = 0;
  {
    test::MallocCounter counter;
    for (int t = 0; t < 12; ++t) {
      o.values[t % kObsDim] = 0.1 * t;
      Privileged a = est->update(o, imu), b = direct.update(o, imu);
      ASSERT_EQ(a.h, b.h);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(est->name(), "mlp:all");
  // A SET file is not an MLP file.
  TensorFile f = read_safetensors(dir / "mlp.safetensors");
  f.metadata["config"] = R"({"model": "set"})";
  write_safetensors(dir / "wrong.safetensors", f);
  EXPECT_THROW(MlpEstimator::load(dir / "wrong.safetensors"), FormatError);
}

TEST(TrainMlp, LearnsTheSyntheticTaskAndBeatsTheMean) {
  Dataset data = test::synthetic_dataset(100, 100, 1);  // 94 inputs: the MLP needs more rows than SET's test
  TrainConfig c = test::tiny_train_config("mlp");  // then a longer run of a wider MLP
  c.mlp.history = 2;
  c.mlp.width = 64;
  c.mlp.layers = 3;
  c.steps = 1000;
  c.batch_size = 64;
  c.chunk_size = 16;
  c.threads = TrainConfig{}.threads;
  c.learning_rate = 1e-3;
  c.adamw.weight_decay = 0.0;
  c.min_learning_rate = 2e-4;
  c.warmup_steps = 20;
  c.eval_every = 50;
  c.val_windows = TrainConfig{}.val_windows;
  auto out = std::filesystem::temp_directory_path() / ("set_est_mlp_" + std::to_string(::getpid())) / "t.safetensors";
  std::filesystem::create_directories(out.parent_path());
  TrainResult r = train_mlp(data, c, out.string());
  EXPECT_LT(r.best_val_loss, r.mean_predictor_val_loss / 10) << r.best_val_loss << " vs " << r.mean_predictor_val_loss;
  EXPECT_LT(r.best_val_loss, r.initial_val_loss / 10);
  EXPECT_EQ(load_mlp_model(out).params, r.best_params);
  c.threads = 1;
  c.steps = 20;
  c.mlp.dropout = 0.2;
  TrainResult one = train_mlp(data, c, "");
  c.threads = 2;
  EXPECT_EQ(train_mlp(data, c, "").best_params, one.best_params);
}
