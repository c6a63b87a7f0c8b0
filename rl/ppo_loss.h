#pragma once
// PPO's loss on one minibatch (Schulman et al. 2017, as rsl_rl computes it), and its gradient:
//   ratio     = exp(log pi(a|s) - log pi_old(a|s))
//   surrogate = mean(-min(ratio A, clamp(ratio, 1 - clip, 1 + clip) A))
//   value     = mean(max((V - R)^2, (V_old + clamp(V - V_old, -clip, clip) - R)^2))   (clipped)
//             = mean((V - R)^2)                                                      (unclipped)
//   loss      = surrogate + value_coef value - entropy_coef entropy
// with A the (already normalized) advantages, R the returns, V_old and pi_old the rollout's.
// Also reported: the mean KL(pi_old || pi) of the diagonal Gaussians (for the adaptive learning
// rate) and the fraction of samples whose ratio is outside the clip range.
#include "rl/actor_critic.h"

namespace set {

struct PpoLossConfig {
  double clip = 0.2;
  double value_coef = 1.0;
  bool clipped_value_loss = true;
  double entropy_coef = 0.01;
};

// One minibatch, row-major, B rows.
template <typename T>
struct PpoMinibatch {
  int size = 0;
  const T* obs = nullptr;           // (B, obs_dim), normalized
  const T* actions = nullptr;       // (B, act_dim)
  const T* old_log_prob = nullptr;  // (B)
  const T* old_value = nullptr;     // (B)
  const T* old_mean = nullptr;      // (B, act_dim)
  const T* old_log_std = nullptr;   // (act_dim): one per rollout (the std is state-independent)
  const T* advantages = nullptr;    // (B)
  const T* returns = nullptr;       // (B)
};

template <typename T>
struct PpoLossTerms {
  T loss = 0, surrogate = 0, value_loss = 0, entropy = 0;
  T kl = 0;             // mean KL(pi_old || pi)
  T clip_fraction = 0;  // |ratio - 1| > clip
};

// The loss at params; when grad is not null, adds d(loss)/d(params) to it (actor, log_std, critic).
template <typename T>
PpoLossTerms<T> ppo_loss(const PpoLossConfig& config, const ActorCriticLayout& layout, const T* params,
                         const PpoMinibatch<T>& batch, ActorCriticCache<T>& cache, T* grad);

}  // namespace set
