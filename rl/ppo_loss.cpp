#include "rl/ppo_loss.h"

#include <algorithm>
#include <cmath>

namespace set {

template <typename T>
PpoLossTerms<T> ppo_loss(const PpoLossConfig& c, const ActorCriticLayout& L, const T* P, const PpoMinibatch<T>& mb,
                         ActorCriticCache<T>& cache, T* G) {
  const int B = mb.size, A = L.actor.out();
  actor_critic_forward(L, P, B, mb.obs, cache);
  const T* log_std = P + L.log_std;
  const RowMat<T>& mean = cache.actor.out;
  const RowMat<T>& value = cache.critic.out;
  const T inv_b = T(1) / T(B);
  const T lo = T(1 - c.clip), hi = T(1 + c.clip);
  if (G) {
    cache.actor.d_out.setZero(B, A);
    cache.critic.d_out.setZero(B, 1);
  }
  PpoLossTerms<T> out;
  for (int b = 0; b < B; ++b) {
    const T* action = mb.actions + static_cast<size_t>(b) * A;
    const T log_prob = gaussian_log_prob(action, &mean(b, 0), log_std, A);
    const T ratio = std::exp(log_prob - mb.old_log_prob[b]);
    const T adv = mb.advantages[b];
    const T unclipped = ratio * adv, clipped = std::clamp(ratio, lo, hi) * adv;
    // min(unclipped, clipped): the clipped branch has no gradient when it is the smaller one.
    const bool use_unclipped = unclipped <= clipped;
    out.surrogate -= std::min(unclipped, clipped);
    if (ratio < lo || ratio > hi) out.clip_fraction += 1;

    // Value loss.
    const T v = value(b, 0), ret = mb.returns[b];
    T d_value;
    if (c.clipped_value_loss) {
      const T v_clipped = mb.old_value[b] + std::clamp(v - mb.old_value[b], T(-c.clip), T(c.clip));
      const T e1 = (v - ret) * (v - ret), e2 = (v_clipped - ret) * (v_clipped - ret);
      out.value_loss += std::max(e1, e2);
      const bool inside = std::abs(v - mb.old_value[b]) < T(c.clip);
      d_value = e1 >= e2 ? T(2) * (v - ret) : (inside ? T(2) * (v_clipped - ret) : T(0));
    } else {
      out.value_loss += (v - ret) * (v - ret);
      d_value = T(2) * (v - ret);
    }

    // KL(old || new) per action: log(s/s_old) + (s_old^2 + (m_old - m)^2) / (2 s^2) - 1/2.
    for (int a = 0; a < A; ++a) {
      const T dm = mb.old_mean[static_cast<size_t>(b) * A + a] - mean(b, a);
      const T var_ratio = std::exp(T(2) * (mb.old_log_std[a] - log_std[a]));
      out.kl += log_std[a] - mb.old_log_std[a] + T(0.5) * (var_ratio + dm * dm * std::exp(T(-2) * log_std[a])) - T(0.5);
    }

    if (!G) continue;
    const T d_log_prob = use_unclipped ? -adv * ratio * inv_b : T(0);
    for (int a = 0; a < A; ++a) {
      const T inv_var = std::exp(T(-2) * log_std[a]);
      const T diff = action[a] - mean(b, a);
      cache.actor.d_out(b, a) = d_log_prob * diff * inv_var;            // d log_prob / d mean
      G[L.log_std + a] += d_log_prob * (diff * diff * inv_var - T(1));  // d log_prob / d log_std
    }
    cache.critic.d_out(b, 0) = T(c.value_coef) * d_value * inv_b;
  }
  const T entropy = gaussian_entropy(log_std, A);  // the same for every sample
  out.surrogate *= inv_b;
  out.value_loss *= inv_b;
  out.entropy = entropy;
  out.kl *= inv_b;
  out.clip_fraction *= inv_b;
  out.loss = out.surrogate + T(c.value_coef) * out.value_loss - T(c.entropy_coef) * entropy;
  if (G) {
    for (int a = 0; a < A; ++a) G[L.log_std + a] -= T(c.entropy_coef);  // d entropy / d log_std = 1
    actor_critic_backward(L, P, B, mb.obs, cache, G);
  }
  return out;
}

template PpoLossTerms<float> ppo_loss<float>(const PpoLossConfig&, const ActorCriticLayout&, const float*,
                                             const PpoMinibatch<float>&, ActorCriticCache<float>&, float*);
template PpoLossTerms<double> ppo_loss<double>(const PpoLossConfig&, const ActorCriticLayout&, const double*,
                                               const PpoMinibatch<double>&, ActorCriticCache<double>&, double*);

}  // namespace set
