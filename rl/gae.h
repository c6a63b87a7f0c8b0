#pragma once
// Generalized advantage estimation (Schulman et al. 2016) over a rollout of T steps x N envs.
// Arrays are time-major: step t of env e at t * N + e. After step t an episode may end:
//   done (terminal: the robot fell):  delta = r - V(s_t), and nothing flows back from later steps
//   truncated (time limit, not done): delta = r + gamma V(s_final) - V(s_t), V(s_final) the value of
//                                     the observation the episode ended in (before the reset)
//   neither:                          delta = r + gamma V(s_{t+1}) - V(s_t), V(s_T) = last_values
//   A_t = delta_t + gamma lambda A_{t+1} (within the episode);  return_t = A_t + V(s_t)
// A step both done and truncated counts as done.
#include <cstdint>

namespace set {

struct GaeRollout {
  int steps = 0, envs = 0;
  const float* rewards = nullptr;       // (T, N)
  const float* values = nullptr;        // (T, N): V(s_t)
  const uint8_t* done = nullptr;        // (T, N)
  const uint8_t* truncated = nullptr;   // (T, N)
  const float* final_values = nullptr;  // (T, N): V(s_final), read only where truncated
  const float* last_values = nullptr;   // (N): V(s_T) of the observation after the last step
};

// advantages and returns are (T, N).
void compute_gae(const GaeRollout& rollout, double gamma, double lambda, float* advantages, float* returns);

}  // namespace set
