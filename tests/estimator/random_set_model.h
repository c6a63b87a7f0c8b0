#pragma once
// A SET with random weights for tests: LayerNorm gains around 1, everything else around 0, spread
// `spread`; identity normalization (tests that need another set their own).
#include <cstdint>
#include <vector>

#include "common/random.h"
#include "estimator/set/set_forward.h"
#include "estimator/set/set_model.h"
#include "tests/estimator/test_normalization.h"

namespace set::test {

inline SetModelFile random_set_model(int d, int heads, int blocks, int H, uint64_t seed, double spread,
                                     bool feedback = true) {
  SetModelFile m;
  m.config.feedback = feedback;
  m.config.d_model = d;
  m.config.heads = heads;
  m.config.blocks = blocks;
  m.config.context = H;
  SetLayout L = make_set_layout(m.config);
  Rng rng(seed);
  for (const auto& t : L.params.tensors())
    for (size_t i = 0; i < t.count; ++i) {
      bool gain = t.name.find("ln") != std::string::npos && t.name.ends_with(".weight");
      m.params.push_back(static_cast<float>((gain ? 1.0 : 0.0) + spread * rng.normal()));
    }
  m.normalization = identity_normalization();
  return m;
}

// The training forward pass (double) on the window of the last n ticks up to tick t: the o tokens
// obs[t-n+1..t] and, as o' tokens, what the estimator fed back (out).
inline SetCache<double> forward_on_window(const SetModelFile& m, const std::vector<std::vector<float>>& obs,
                                          const std::vector<std::vector<float>>& out, int t, int n) {
  const SetLayout L = make_set_layout(m.config);
  const std::vector<double> params(m.params.begin(), m.params.end());
  std::vector<double> wo, wp;
  for (int s = t - n + 1; s <= t; ++s) {
    wo.insert(wo.end(), obs[s].begin(), obs[s].end());
    wp.insert(wp.end(), out[s].begin(), out[s].end());
  }
  SetCache<double> cache;
  set_forward<double>(m.config, L, params.data(), {1, n, wo.data(), wp.data(), nullptr}, 0.0, 0, cache);
  return cache;
}

}  // namespace set::test
