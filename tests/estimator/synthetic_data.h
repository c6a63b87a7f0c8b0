#pragma once
// A small synthetic dataset for training tests: smooth random observations per episode, and o'
// a fixed linear, lagged function of them (so it is learnable and needs history).
#include <cmath>

#include "common/random.h"
#include "estimator/dataset.h"
#include "estimator/train/train_config.h"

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

// A model and a run small enough for a unit test: SET of 2 blocks, d_model 16, 2 heads, context 4;
// an MLP of 2 layers of 32 over 3 observations; 5 steps of 16 windows on one thread.
inline TrainConfig tiny_train_config(const std::string& model) {
  TrainConfig c;
  c.model = model;
  c.set.d_model = 16;
  c.set.heads = 2;
  c.set.blocks = 2;
  c.set.context = 4;
  c.mlp.history = 3;
  c.mlp.width = 32;
  c.mlp.layers = 2;
  c.steps = 5;
  c.batch_size = 16;
  c.chunk_size = 8;
  c.threads = 1;
  c.learning_rate = 3e-3;
  c.min_learning_rate = 3e-4;
  c.warmup_steps = 2;
  c.eval_every = 1;
  c.val_windows = 50;
  c.val_fraction = 0.2;
  c.test_fraction = 0.1;
  return c;
}

}  // namespace set::test
