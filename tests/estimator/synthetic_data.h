#pragma once
// A small synthetic dataset for training tests: smooth random observations per episode, and o'
// a fixed linear, lagged function of them (so it is learnable and needs history).
#include <cmath>

#include "common/random.h"
#include "estimator/dataset.h"

namespace set::test {

inline Dataset synthetic_dataset(int episodes, int length, uint64_t seed) {
  Dataset d;
  Rng rng(seed);
  for (int e = 0; e < episodes; ++e) {
    d.episode_start.push_back(d.rows());
    d.episode_tasks.push_back("walk");
    std::vector<float> x(d.obs_dim, 0.f), prev(d.obs_dim, 0.f);
    for (int t = 0; t < length; ++t) {
      prev = x;
      for (int k = 0; k < d.obs_dim; ++k) x[k] = static_cast<float>(0.8 * x[k] + 0.6 * rng.normal());
      d.obs.insert(d.obs.end(), x.begin(), x.end());
      // h around 0.25 m; velocities from current and previous observations.
      d.priv.push_back(0.25f + 0.02f * x[0] + 0.01f * x[5]);
      d.priv.push_back(0.5f * x[1] + 0.3f * prev[1] - 0.2f * x[7]);
      d.priv.push_back(0.4f * prev[2] + 0.2f * x[20]);
      d.priv.push_back(0.3f * x[3] - 0.3f * prev[4]);
    }
  }
  return d;
}

}  // namespace set::test
