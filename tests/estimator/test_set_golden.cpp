// Golden outputs, recorded from the code before the SET ops were shared (set_ops.h): the shipped
// SET and MLP weights on 200 deterministic ticks, 5 training steps of a tiny SET and MLP, and one
// forward + backward pass in float and double. A hash of the raw bits is compared. With
// SET_GOLDEN_DIR set, the raw values are also written there (<name>.bin, doubles) so that a changed
// hash can be looked at value by value.
//
// The MLP's inference is bit-identical to before. The other outputs are not: SET's training
// LayerNorm became layer_norm_row (the inference's), and then every product of SET's and the
// MLP's training and SET's attention went through kernels::gemm, and LayerNorm and softmax through
// their AVX2 kernels (fused multiply-adds, sums in 8 lanes: other roundings). Those outputs keep
// the values from before (golden/<name>.bin) and must stay within 1e-6 of each output's largest
// magnitude; their hashes pin today's bits (on a CPU with AVX2 and FMA, as every machine that
// runs this project's tests has).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/paths.h"
#include "common/random.h"
#include "estimator/mlp/mlp_inference.h"
#include "estimator/set/set_forward.h"
#include "estimator/set/set_inference.h"
#include "estimator/train/train_mlp.h"
#include "estimator/train/train_set.h"
#include "random_set_model.h"
#include "synthetic_data.h"

namespace fs = std::filesystem;
using namespace set;

namespace {

// FNV-1a over the raw bytes of the values, and the values themselves as doubles for the dump.
struct Golden {
  uint64_t hash = 1469598103934665603ull;
  std::vector<double> values;
  template <typename T>
  void add(T v) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    for (unsigned char b : bytes) hash = (hash ^ b) * 1099511628211ull;
    values.push_back(static_cast<double>(v));
  }
  template <typename C>
  void add_all(const C& c) {
    for (auto v : c) add(v);
  }
};

void check(const std::string& name, const Golden& g, uint64_t expected);

// g within tolerance * max |before| of every value from before the LayerNorm was shared.
void check_close_to_before(const std::string& name, const Golden& g, uint64_t expected, double tolerance) {
  const fs::path file = project_root() / "tests/estimator/golden" / (name + ".bin");
  std::ifstream f(file, std::ios::binary);
  ASSERT_TRUE(f) << file;
  std::vector<double> before(g.values.size() + 1);
  f.read(reinterpret_cast<char*>(before.data()), static_cast<std::streamsize>(before.size() * sizeof(double)));
  ASSERT_EQ(static_cast<size_t>(f.gcount()), g.values.size() * sizeof(double)) << file;
  before.pop_back();
  double scale = 0, max_diff = 0;
  for (size_t i = 0; i < before.size(); ++i) {
    scale = std::max(scale, std::abs(before[i]));
    max_diff = std::max(max_diff, std::abs(g.values[i] - before[i]));
  }
  std::printf("golden %-14s max |now - before| %.3g, %.3g of max |value| %.3g\n", name.c_str(), max_diff,
              max_diff / scale, scale);
  EXPECT_LE(max_diff, tolerance * scale) << name;
  check(name, g, expected);
}

void check(const std::string& name, const Golden& g, uint64_t expected) {
  if (const char* dir = std::getenv("SET_GOLDEN_DIR")) {
    std::ofstream f(fs::path(dir) / (name + ".bin"), std::ios::binary);
    f.write(reinterpret_cast<const char*>(g.values.data()), static_cast<std::streamsize>(g.values.size() * sizeof(double)));
  }
  std::printf("golden %-14s 0x%016llxull  (%zu values)\n", name.c_str(), static_cast<unsigned long long>(g.hash),
              g.values.size());
  EXPECT_EQ(g.hash, expected) << name << ": outputs changed";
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

}  // namespace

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

TEST(SetGolden, ShippedSetWeightsOn200Ticks) {
  auto est = SetEstimator::load(project_root() / "assets/weights/set-walk.safetensors");
  const Golden g = run_200_ticks(*est, 11, [&](int t, Golden& out) {
    if (t % 7 == 3) est->replace_last_feedback(Privileged::from_array({0.27, 0.1 * t / 200.0, -0.05, 0.01}));
    if (t % 50 == 49) out.add_all((*est->attention()).weights);
  });
  check_close_to_before("set-walk", g, 0x6b74e237b735e1afull, 1e-6);
}

TEST(SetGolden, ShippedMlpWeightsOn200Ticks) {
  auto est = MlpEstimator::load(project_root() / "assets/weights/mlp-walk.safetensors");
  check("mlp-walk", run_200_ticks(*est, 12, [](int, Golden&) {}), 0x77f88e0135bbe106ull);
}

TEST(SetGolden, FiveTrainingStepsOfATinySetAndMlp) {
  const Dataset data = test::synthetic_dataset(10, 30, 4);
  Golden set_g, mlp_g;
  add_training(set_g, train_set(data, tiny_training("set"), "", nullptr));
  add_training(mlp_g, train_mlp(data, tiny_training("mlp"), "", nullptr));
  check_close_to_before("train-set", set_g, 0x3c817fe07682135eull, 1e-6);
  check_close_to_before("train-mlp", mlp_g, 0xea571919d8ad4339ull, 1e-6);
}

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

TEST(SetGolden, ForwardBackwardInFloatAndDouble) {
  check_close_to_before("fwd-bwd-float", forward_backward<float>(), 0xb93fa004174b74edull, 1e-6);
  check_close_to_before("fwd-bwd-double", forward_backward<double>(), 0x3bd790087fb09662ull, 1e-6);
}
