#include "rl/gae.h"

#include <cstddef>

namespace set {

void compute_gae(const GaeRollout& r, double gamma, double lambda, float* advantages, float* returns) {
  const int N = r.envs;
  for (int e = 0; e < N; ++e) {
    double next_value = r.last_values[e], next_advantage = 0;
    for (int t = r.steps - 1; t >= 0; --t) {
      const size_t i = static_cast<size_t>(t) * N + e;
      const double value = r.values[i];
      double advantage;
      if (r.done[i]) {
        advantage = r.rewards[i] - value;
      } else if (r.truncated[i]) {
        advantage = r.rewards[i] + gamma * r.final_values[i] - value;
      } else {
        advantage = r.rewards[i] + gamma * next_value - value + gamma * lambda * next_advantage;
      }
      advantages[i] = static_cast<float>(advantage);
      returns[i] = static_cast<float>(advantage + value);
      next_value = value;
      next_advantage = advantage;
    }
  }
}

}  // namespace set
