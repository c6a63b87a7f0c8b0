// Our SET against the same architecture written in PyTorch (tests/estimator/torch_reference.py,
// Debian's python3-torch): the shipped weights and a small model with a shorter window, loaded by
// PyTorch from our safetensors as they are, on random inputs. Both our paths are compared: the
// training forward pass and the tick-by-tick inference (teacher-forced, last step of the window).
// Bar: max |ours - PyTorch| <= 1e-4 * max |y|.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <unistd.h>

#include "tests/estimator/test_normalization.h"
#include "common/paths.h"
#include "common/random.h"
#include "estimator/io/npy.h"
#include "estimator/set/set_forward.h"
#include "estimator/set/set_inference.h"

namespace fs = std::filesystem;
using namespace set;

namespace {

struct Compared {
  double max_diff_forward = 0, max_diff_inference = 0, max_y = 0;
};

Compared compare_with_torch(const fs::path& weights, int sequences, int steps, uint64_t seed) {
  const SetModelFile model = load_set_model(weights);
  const SetConfig& c = model.config;
  const SetLayout layout = make_set_layout(c);
  Rng rng(seed);
  std::vector<float> obs(static_cast<size_t>(sequences) * steps * c.obs_dim), priv(static_cast<size_t>(sequences) * steps * c.priv_dim);
  for (float& v : obs) v = static_cast<float>(rng.normal());
  for (float& v : priv) v = static_cast<float>(rng.normal());

  const fs::path dir = fs::temp_directory_path() / ("torch_ref_" + std::to_string(::getpid()) + "_" + std::to_string(seed));
  fs::create_directories(dir);
  write_npy(dir / "obs.npy", obs.data(), static_cast<int64_t>(sequences) * steps, c.obs_dim);
  write_npy(dir / "priv.npy", priv.data(), static_cast<int64_t>(sequences) * steps, c.priv_dim);
  const std::string script = (project_root() / "tests/estimator/torch_reference.py").string();
  const std::string run = "/usr/bin/python3 " + script + " forward " + weights.string() + " " + (dir / "obs.npy").string() +
                          " " + (dir / "priv.npy").string() + " " + std::to_string(steps) + " " + (dir / "out.npy").string();
  EXPECT_EQ(std::system(run.c_str()), 0) << run << " (needs Debian's python3-torch)";
  const NpyMatrix torch_out = read_npy_matrix(dir / "out.npy", c.priv_dim);  // (B n, priv_dim)
  fs::remove_all(dir);
  EXPECT_EQ(torch_out.values.size(), static_cast<size_t>(sequences) * steps * c.priv_dim);

  // Ours, training forward pass (no dropout).
  SetBatch<float> batch{sequences, steps, obs.data(), priv.data(), nullptr};
  SetCache<float> cache;
  set_forward(c, layout, model.params.data(), batch, 0.0, 1, cache);
  Compared r;
  for (int i = 0; i < sequences * steps; ++i)
    for (int k = 0; k < c.priv_dim; ++k) {
      const double t = torch_out.values[static_cast<size_t>(i) * c.priv_dim + k];
      r.max_y = std::max(r.max_y, std::abs(t));
      r.max_diff_forward = std::max(r.max_diff_forward, std::abs(cache.pred(i, k) - t));
    }
  // Ours, inference: one sequence fed tick by tick, its fed-back tokens replaced by the inputs.
  for (int b = 0; b < sequences; ++b) {
    SetEstimator est(model);
    std::vector<float> out(c.priv_dim);
    for (int s = 0; s < steps; ++s) {
      const size_t row = static_cast<size_t>(b) * steps + s;
      est.update_normalized(&obs[row * c.obs_dim], out.data());
      std::array<double, kPrivDim> truth{};
      for (int k = 0; k < kPrivDim; ++k)
        truth[k] = priv[row * c.priv_dim + k] * model.normalization.priv_std[k] + model.normalization.priv_mean[k];
      est.replace_last_feedback(Privileged::from_array(truth));
    }
    const size_t last = static_cast<size_t>(b) * steps + steps - 1;
    for (int k = 0; k < c.priv_dim; ++k)
      r.max_diff_inference =
          std::max(r.max_diff_inference, std::abs(out[k] - static_cast<double>(torch_out.values[last * c.priv_dim + k])));
  }
  std::printf("%s: max |ours - PyTorch| forward %.3g, inference %.3g; max |y| %.3g\n", weights.filename().c_str(),
              r.max_diff_forward, r.max_diff_inference, r.max_y);
  return r;
}

}  // namespace

TEST(TorchReference, ShippedSetMatchesPyTorchOnRandomInputs) {
  const fs::path weights = project_root() / "assets/weights/set-walk.safetensors";
  ASSERT_TRUE(fs::exists(weights));
  const Compared r = compare_with_torch(weights, 4, 20, 1);
  ASSERT_GT(r.max_y, 0.1);
  EXPECT_LE(r.max_diff_forward, 1e-4 * r.max_y) << "max |y| " << r.max_y;
  EXPECT_LE(r.max_diff_inference, 1e-4 * r.max_y) << "max |y| " << r.max_y;
}

namespace {

// A small SET with a shorter window than its context, its weights perturbed off the init's zeros and ones.
Compared compare_small_model_with_torch(bool feedback) {
  SetModelFile m;
  m.config.d_model = 16;
  m.config.heads = 2;
  m.config.blocks = 2;
  m.config.context = 8;
  m.config.feedback = feedback;
  m.params = init_set_params(m.config, 5);
  Rng rng(9);
  for (float& p : m.params) p += static_cast<float>(0.05 * rng.normal());
  m.normalization = test::identity_normalization();
  const fs::path weights = fs::temp_directory_path() / ("torch_ref_small_" + std::to_string(::getpid()) + ".safetensors");
  save_set_model(weights, m);
  const Compared r = compare_with_torch(weights, 3, 5, 2);  // 5 < H = 8 steps
  fs::remove(weights);
  return r;
}

}  // namespace

TEST(TorchReference, SmallModelWithAShorterWindowMatchesPyTorch) {
  const Compared r = compare_small_model_with_torch(true);
  ASSERT_GT(r.max_y, 0.01);
  EXPECT_LE(r.max_diff_forward, 1e-4 * r.max_y) << "max |y| " << r.max_y;
  EXPECT_LE(r.max_diff_inference, 1e-4 * r.max_y) << "max |y| " << r.max_y;
}

TEST(TorchReference, SmallModelWithoutFeedbackMatchesPyTorch) {
  const Compared r = compare_small_model_with_torch(false);
  ASSERT_GT(r.max_y, 0.01);
  EXPECT_LE(r.max_diff_forward, 1e-4 * r.max_y) << "max |y| " << r.max_y;
  EXPECT_LE(r.max_diff_inference, 1e-4 * r.max_y) << "max |y| " << r.max_y;
}
