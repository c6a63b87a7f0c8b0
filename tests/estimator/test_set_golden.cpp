// Golden outputs of SET and the MLP: the shipped SET and MLP weights on 200 deterministic ticks,
// 5 training steps of a tiny SET and MLP, and one forward + backward pass in float and double.
// Each output's values are stored in golden/<name>.bin (doubles in the order computed, recorded
// on the AVX2 path) and the outputs must stay within kTolerance of them, relative to the output's
// largest magnitude. The kernels' AVX2 + FMA path and their portable path round differently
// (fused multiply-adds, sums in 8 lanes): each output is computed on both paths where the CPU has
// AVX2 and FMA (on the portable one elsewhere) and each is held to the same values, so the test
// holds on any x86-64, while a changed weight (1e-3 on one weight of the shipped SET:
// APerturbedWeightFallsOutsideTheTolerance) or a changed formula falls outside it.
//
// With SET_GOLDEN_DIR set, each output's values are written there (<name>.bin): to look at a
// change value by value, or to record the values anew after a deliberate change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "common/paths.h"
#include "common/random.h"
#include "estimator/mlp/mlp_inference.h"
#include "estimator/nn/kernels.h"
#include "estimator/set/set_forward.h"
#include "estimator/set/set_inference.h"
#include "estimator/train/train_mlp.h"
#include "estimator/train/train_set.h"
#include "random_set_model.h"
#include "synthetic_data.h"

namespace fs = std::filesystem;
using namespace set;

namespace {

// The largest |now - golden| allowed, as a fraction of an output's largest |golden| value: some
// ten times what the two kernel paths differ by (up to 4e-7), a thirtieth of what one weight of
// the shipped SET moved by 1e-3 does (9e-5).
constexpr double kTolerance = 3e-6;

// An output's values, as doubles.
struct Golden {
  std::vector<double> values;
  template <typename T>
  void add(T v) {
    values.push_back(static_cast<double>(v));
  }
  template <typename C>
  void add_all(const C& c) {
    for (auto v : c) add(v);
  }
};

std::vector<double> read_golden(const std::string& name) {
  const fs::path file = project_root() / "tests/estimator/golden" / (name + ".bin");
  std::ifstream f(file, std::ios::binary);
  if (!f) {
    ADD_FAILURE() << "cannot read " << file;
    return {};
  }
  std::vector<double> values;
  double v;
  while (f.read(reinterpret_cast<char*>(&v), sizeof v)) values.push_back(v);
  return values;
}

// max |now - golden| / max |golden| over the output's values; infinity when the counts differ.
double deviation(const Golden& g, const std::vector<double>& golden) {
  if (g.values.size() != golden.size()) return INFINITY;
  double scale = 0, max_diff = 0;
  for (size_t i = 0; i < golden.size(); ++i) {
    scale = std::max(scale, std::abs(golden[i]));
    max_diff = std::max(max_diff, std::abs(g.values[i] - golden[i]));  // NaN: fails below
    if (std::isnan(g.values[i])) return INFINITY;
  }
  return max_diff / scale;
}

// Runs make() on each kernel path this CPU has (AVX2 + FMA where it has them, and the portable
// loops) and holds each output to the golden values of `name`.
void check(const std::string& name, const std::function<Golden()>& make) {
  const std::vector<double> golden = read_golden(name);
  const bool has_avx2 = kernels::using_avx2();
  for (bool avx2 : {true, false}) {
    if (avx2 && !has_avx2) continue;
    kernels::set_avx2_enabled(avx2);
    const Golden g = make();
    kernels::set_avx2_enabled(true);
    const char* path = avx2 ? "avx2" : "portable";
    if (const char* dir = std::getenv("SET_GOLDEN_DIR"); dir && avx2 == has_avx2) {
      std::ofstream f(fs::path(dir) / (name + ".bin"), std::ios::binary);
      f.write(reinterpret_cast<const char*>(g.values.data()),
              static_cast<std::streamsize>(g.values.size() * sizeof(double)));
    }
    ASSERT_EQ(g.values.size(), golden.size()) << name << " (" << path << "): another number of values";
    const double d = deviation(g, golden);
    std::printf("golden %-14s %-8s max |now - golden| %.3g of max |golden| (%zu values)\n", name.c_str(), path, d,
                golden.size());
    EXPECT_LE(d, kTolerance) << name << " (" << path << "): outputs changed";
  }
}

// 200 ticks of smooth random observations around the walking pose's scale.
std::vector<Observation> synthetic_ticks(int ticks, uint64_t seed) {
  Rng rng(seed);
  std::vector<Observation> out(ticks);
  Observation o;
  for (int t = 0; t < ticks; ++t) {
    for (double& v : o.values) v = 0.8 * v + 0.3 * rng.normal();
    out[t] = o;
  }
  return out;
}

void add_privileged(Golden& g, const Privileged& p) { g.add_all(p.as_array()); }

TrainConfig tiny_training(const std::string& model) {
  TrainConfig c = test::tiny_train_config(model);
  c.set.dropout = 0.1;
  c.mlp.dropout = 0.1;
  c.feedback_noise_std = 0.1;
  return c;
}

void add_training(Golden& g, const TrainResult& r) {
  for (const TrainProgress& p : r.curve) {
    g.add(p.train_loss);
    g.add(p.val_loss);
    g.add(p.grad_norm);
  }
  g.add(r.initial_val_loss);
  g.add(r.best_val_loss);
  g.add_all(r.best_params);
}

// 200 ticks through est.update() (reset at tick 120), each estimate recorded; after_tick(t, g)
// may record or do more.
template <typename F>
Golden run_200_ticks(Estimator& est, uint64_t seed, F&& after_tick) {
  Golden g;
  ImuExtension imu;
  const auto ticks = synthetic_ticks(200, seed);
  for (int t = 0; t < 200; ++t) {
    if (t == 120) est.reset();
    add_privileged(g, est.update(ticks[t], imu));
    after_tick(t, g);
  }
  return g;
}

// The shipped SET on 200 ticks, with teacher forcing now and then and its attention every 50 ticks.
Golden set_on_200_ticks(const SetModelFile& model) {
  SetEstimator est(model);
  return run_200_ticks(est, 11, [&](int t, Golden& out) {
    if (t % 7 == 3) est.replace_last_feedback(Privileged::from_array({0.27, 0.1 * t / 200.0, -0.05, 0.01}));
    if (t % 50 == 49) out.add_all((*est.attention()).weights);
  });
}

SetModelFile shipped_set() { return load_set_model(project_root() / "assets/weights/set-walk.safetensors"); }

// One forward and backward pass with dropout, in float (training) and double (the gradient check).
template <typename T>
Golden forward_backward() {
  const SetModelFile m = test::random_set_model(16, 2, 2, 5, 21, 0.2);
  const SetLayout L = make_set_layout(m.config);
  const std::vector<T> params(m.params.begin(), m.params.end());
  const int B = 3, n = 5;
  Rng rng(22);
  std::vector<T> obs(B * n * m.config.obs_dim), priv(B * n * m.config.priv_dim), target(priv.size());
  for (T& v : obs) v = static_cast<T>(rng.normal());
  for (T& v : priv) v = static_cast<T>(rng.normal());
  for (T& v : target) v = static_cast<T>(rng.normal());
  SetCache<T> cache;
  const SetBatch<T> batch{B, n, obs.data(), priv.data(), target.data()};
  Golden g;
  g.add(set_forward<T>(m.config, L, params.data(), batch, 0.2, 23, cache));
  std::vector<T> grad(params.size(), T(0));
  set_backward<T>(m.config, L, params.data(), batch, cache, T(0.5), grad.data());
  g.add_all(grad);
  for (int i = 0; i < cache.pred.size(); ++i) g.add(cache.pred.data()[i]);
  return g;
}

}  // namespace

TEST(SetGolden, ShippedSetWeightsOn200Ticks) {
  const SetModelFile model = shipped_set();
  check("set-walk", [&] { return set_on_200_ticks(model); });
}

TEST(SetGolden, ShippedMlpWeightsOn200Ticks) {
  check("mlp-walk", [] {
    auto est = MlpEstimator::load(project_root() / "assets/weights/mlp-walk.safetensors");
    return run_200_ticks(*est, 12, [](int, Golden&) {});
  });
}

TEST(SetGolden, FiveTrainingStepsOfATinySetAndMlp) {
  const Dataset data = test::synthetic_dataset(10, 30, 4);
  check("train-set", [&] {
    Golden g;
    add_training(g, train_set(data, tiny_training("set"), "", nullptr));
    return g;
  });
  check("train-mlp", [&] {
    Golden g;
    add_training(g, train_mlp(data, tiny_training("mlp"), "", nullptr));
    return g;
  });
}

TEST(SetGolden, ForwardBackwardInFloatAndDouble) {
  check("fwd-bwd-float", forward_backward<float>);
  check("fwd-bwd-double", forward_backward<double>);
}

// The tolerance is no blanket: one weight of the shipped SET (in its first block's MLP) moved by
// 1e-3 moves the outputs far beyond it.
TEST(SetGolden, APerturbedWeightFallsOutsideTheTolerance) {
  SetModelFile model = shipped_set();
  const SetLayout L = make_set_layout(model.config);
  model.params[L.blocks[0].fc_w] += 1e-3f;
  const double d = deviation(set_on_200_ticks(model), read_golden("set-walk"));
  std::printf("golden set-walk, one weight + 1e-3: max |now - golden| %.3g of max |golden|\n", d);
  EXPECT_GT(d, 10 * kTolerance);
}
