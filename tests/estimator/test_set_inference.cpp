// SetEstimator: the per-tick path equals the training forward pass on the same window, feeds back
// its own outputs, allocates nothing per tick, and loads only matching weight files.
#include <gtest/gtest.h>

#include <filesystem>

#include "estimator/set/set_forward.h"
#include "estimator/set/set_inference.h"
#include "malloc_counter.h"
#include "random_set_model.h"

using namespace set;

namespace {

SetModelFile random_model(int d, int heads, int blocks, int H, uint64_t seed) {
  SetModelFile m = test::random_set_model(d, heads, blocks, H, seed, 0.2);
  m.normalization = test::test_normalization(0.1f, 2, {0.25f, 0.5f, 0, 0}, {0.05f, 0.5f, 0.3f, 0.2f});
  return m;
}

}  // namespace

TEST(SetInference, EqualsTrainingForwardOnTheSameWindowWhileFillingAndSliding) {
  const int H = 5;
  SetModelFile m = random_model(32, 4, 3, H, 3);
  SetEstimator est(m);
  Rng rng(5);
  std::vector<std::vector<float>> obs, out;
  for (int t = 0; t < 2 * H + 3; ++t) {
    obs.emplace_back(kObsDim);
    for (float& v : obs.back()) v = static_cast<float>(rng.normal());
    out.emplace_back(kPrivDim);
    est.update_normalized(obs.back().data(), out.back().data());
    const int n = std::min(t + 1, H);
    EXPECT_EQ(est.window_steps(), n);
    // The same window through the training forward pass: o tokens, and its own outputs as o' tokens.
    const SetCache<double> cache = test::forward_on_window(m, obs, out, t, n);
    for (int k = 0; k < kPrivDim; ++k)
      EXPECT_NEAR(out[t][k], cache.pred(n - 1, k), 1e-5) << "tick " << t << " dim " << k;
  }
}

TEST(SetInference, AllocatesNothingPerTickAndBuffersKeepTheirCapacity) {
  for (int d : {64, 128}) {
    SetEstimator est(random_model(d, 4, 6, 20, 1));
    const size_t capacity = est.buffer_capacity();
    const size_t allocations =
        test::allocations_over_updates(est, 45, 2, [](const Privileged& p) { EXPECT_TRUE(std::isfinite(p.h)); });
    EXPECT_EQ(allocations, 0u) << "d = " << d;
    EXPECT_EQ(est.buffer_capacity(), capacity);
    // The counter itself works: a vector allocates.
    test::MallocCounter counter;
    std::vector<int> v(100);
    EXPECT_GE(counter.count(), 1u);
  }
}

TEST(SetInference, ResetStartsAFreshWindowAndTruthCanReplaceTheFeedback) {
  SetEstimator est(random_model(16, 2, 2, 4, 9));
  Observation o;
  ImuExtension imu;
  for (int k = 0; k < kObsDim; ++k) o.values[k] = 0.01 * k;
  Privileged first = est.update(o, imu);
  est.update(o, imu);
  Privileged third = est.update(o, imu);
  est.reset();
  EXPECT_EQ(est.window_steps(), 0);
  Privileged again = est.update(o, imu);
  EXPECT_DOUBLE_EQ(first.h, again.h);
  EXPECT_DOUBLE_EQ(first.vx, again.vx);
  // Teacher forcing changes the next output, because the o' token changed.
  est.replace_last_feedback({0.6, 2.0, -1.0, 0.5});
  est.update(o, imu);
  Privileged forced = est.update(o, imu);
  EXPECT_NE(forced.h, third.h);
}

TEST(SetInference, SaveLoadRoundTripAndMismatchedFilesAreClearErrors) {
  auto dir = std::filesystem::temp_directory_path() / ("set_est_inf_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  SetModelFile m = random_model(16, 2, 2, 4, 4);
  save_set_model(dir / "m.safetensors", m);
  auto loaded = SetEstimator::load(dir / "m.safetensors", "set:all");
  SetEstimator direct(m);
  Observation o;
  ImuExtension imu;
  o.values[3] = 0.5;
  EXPECT_FLOAT_EQ(static_cast<float>(loaded->update(o, imu).vx), static_cast<float>(direct.update(o, imu).vx));
  EXPECT_EQ(loaded->name(), "set:all");
  EXPECT_EQ(loaded->config().d_model, 16);

  // A tensor of the wrong shape: the config says d = 16, the file holds d = 8 for one tensor.
  TensorFile f = read_safetensors(dir / "m.safetensors");
  TensorFile bad;
  bad.metadata = f.metadata;
  for (const auto& v : f.tensors()) {
    std::vector<int64_t> shape = v.shape;
    if (v.name == "ln_f.bias") shape = {8};
    bad.add(v.name, shape, f.buffer().data() + v.offset);
  }
  write_safetensors(dir / "bad.safetensors", bad);
  try {
    SetEstimator::load(dir / "bad.safetensors");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("ln_f.bias"), std::string::npos) << e.what();
  }
  // A model for another observation size.
  SetModelFile other = m;
  other.config.obs_dim = 46;
  other.normalization.obs_mean.resize(46);
  other.normalization.obs_std.resize(46);
  other.params = init_set_params(other.config, 1);
  save_set_model(dir / "other.safetensors", other);
  EXPECT_THROW(SetEstimator::load(dir / "other.safetensors"), FormatError);
  // Missing metadata.
  f.metadata.erase("config");
  write_safetensors(dir / "nometa.safetensors", f);
  EXPECT_THROW(load_set_model(dir / "nometa.safetensors"), FormatError);
}

// The ablation without fed-back o' (feedback false): o tokens only, the same as the training pass
// on the window, deaf to whatever is fed back, and the setting survives the weight file.
TEST(SetInference, WithoutFeedbackReadsOTokensOnlyAndRoundTripsTheSetting) {
  const int H = 4;
  SetModelFile m = test::random_set_model(16, 2, 2, H, 6, 0.2, false);
  m.normalization = test::test_normalization(0.1f, 2, {0.25f, 0.5f, 0, 0}, {0.05f, 0.5f, 0.3f, 0.2f});
  EXPECT_EQ(m.params.size(), make_set_layout(m.config).params.total());
  SetEstimator est(m), replaced(m);
  Rng rng(8);
  std::vector<std::vector<float>> obs, out;
  for (int t = 0; t < 2 * H + 1; ++t) {
    obs.emplace_back(kObsDim);
    for (float& v : obs.back()) v = static_cast<float>(rng.normal());
    out.emplace_back(kPrivDim);
    est.update_normalized(obs.back().data(), out.back().data());
    const int n = std::min(t + 1, H);
    const SetCache<double> cache = test::forward_on_window(m, obs, out, t, n);
    for (int k = 0; k < kPrivDim; ++k) EXPECT_NEAR(out[t][k], cache.pred(n - 1, k), 1e-5) << "tick " << t;
    std::vector<float> other(kPrivDim);
    replaced.update_normalized(obs.back().data(), other.data());
    replaced.replace_last_feedback(Privileged{});  // nothing is fed back, so nothing changes
    EXPECT_EQ(other, out[t]);
  }
  auto dir = std::filesystem::temp_directory_path() / ("set_est_inf_nofb_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  save_set_model(dir / "m.safetensors", m);
  const SetModelFile loaded = load_set_model(dir / "m.safetensors");
  EXPECT_FALSE(loaded.config.feedback);
  EXPECT_EQ(loaded.params, m.params);
  const TensorFile f = read_safetensors(dir / "m.safetensors");
  for (const auto& v : f.tensors()) EXPECT_NE(v.name.rfind("embed_priv", 0), 0u) << v.name;
  EXPECT_EQ(nlohmann::json::parse(f.meta("config")).at("feedback"), false);
  save_set_model(dir / "fb.safetensors", random_model(16, 2, 2, H, 6));
  EXPECT_FALSE(nlohmann::json::parse(read_safetensors(dir / "fb.safetensors").meta("config")).contains("feedback"))
      << "the default leaves weight files as they are";
}
