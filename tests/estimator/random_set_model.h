#pragma once
// A SET with random weights for tests: LayerNorm gains around 1, everything else around 0, spread
// `spread`; identity normalization (tests that need another set their own).
#include <cstdint>

#include "common/random.h"
#include "estimator/set/set_model.h"
#include "tests/estimator/test_normalization.h"

namespace set::test {

inline SetModelFile random_set_model(int d, int heads, int blocks, int H, uint64_t seed, double spread) {
  SetModelFile m;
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
  m.normalization = test_normalization(0, 1, {0, 0, 0, 0}, {1, 1, 1, 1});
  return m;
}

}  // namespace set::test
