#pragma once
// PPO's networks: a Gaussian policy and a separate value function, in one flat parameter buffer so
// that one optimizer and one global gradient norm cover both (as rsl_rl's ActorCritic).
//   actor:  obs (B, obs_dim) -> ELU MLP -> mean (B, act_dim);  std = exp(log_std), one learned
//           value per action, independent of the state, initialized to log(init_std)
//   critic: obs (B, obs_dim) -> ELU MLP -> value (B, 1)
// Observations here are already normalized (RunningNormalizer). Tensors: "actor.layers.<i>.*",
// "actor.log_std" (act_dim), "critic.layers.<i>.*"; the last layer of each MLP is its head.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "common/random.h"
#include "estimator/nn/params.h"
#include "rl/elu_mlp.h"

namespace set {

struct ActorCriticConfig {
  int obs_dim = 0;
  int act_dim = 0;
  std::vector<int> actor_hidden = {128, 128};  // rsl_rl uses 512-256-128; 128-128 suits 2 cores
  std::vector<int> critic_hidden = {128, 128};
  double init_std = 1.0;  // initial action noise

  nlohmann::json to_json() const;
  bool operator==(const ActorCriticConfig&) const = default;
};

struct ActorCriticLayout {
  EluMlp actor, critic;
  size_t log_std = 0;  // offset of act_dim values
  ParamList params;
};
ActorCriticLayout make_actor_critic_layout(const ActorCriticConfig& config);
// Hidden weights N(0, 1/in), the actor's head N(0, 0.01^2/in) (actions start near 0), the
// critic's head N(0, 1/in), zero biases, log_std = log(init_std).
std::vector<float> init_actor_critic_params(const ActorCriticConfig& config, uint64_t seed);

// log N(a; mean, diag(exp(log_std))^2) summed over the actions, and the Gaussian's entropy.
template <typename T>
T gaussian_log_prob(const T* action, const T* mean, const T* log_std, int act_dim);
template <typename T>
T gaussian_entropy(const T* log_std, int act_dim);

template <typename T>
struct ActorCriticCache {
  EluMlpCache<T> actor, critic;  // actor.out: mean (B, act_dim); critic.out: value (B, 1)
};
// Both networks on obs (B, obs_dim).
template <typename T>
void actor_critic_forward(const ActorCriticLayout& layout, const T* params, int batch, const T* obs,
                          ActorCriticCache<T>& cache);
// Accumulates into grad the gradient given d(loss)/d(mean) in cache.actor.d_out (B, act_dim) and
// d(loss)/d(value) in cache.critic.d_out (B, 1). log_std's gradient is the caller's (it has no
// path through the networks).
template <typename T>
void actor_critic_backward(const ActorCriticLayout& layout, const T* params, int batch, const T* obs,
                           ActorCriticCache<T>& cache, T* grad);

// The float networks as a rollout and deployment uses them, with preallocated buffers.
class ActorCritic {
 public:
  ActorCritic(const ActorCriticConfig& config, uint64_t seed);

  struct Sample {
    RowMat<float> action;  // (B, act_dim) = mean + std * N(0, 1)
    RowMat<float> mean;    // (B, act_dim)
    Vec<float> log_prob;   // (B)
    Vec<float> value;      // (B)
  };
  // Samples an action per row of obs (B, obs_dim); row b draws its noise from rngs[b].
  const Sample& act(const float* obs, int batch, Rng* rngs);
  // The deterministic action for deployment: the mean, (B, act_dim).
  const RowMat<float>& mean_action(const float* obs, int batch);
  // The critic alone, (B).
  const Vec<float>& value(const float* obs, int batch);

  const ActorCriticConfig& config() const { return config_; }
  const ActorCriticLayout& layout() const { return layout_; }
  std::vector<float>& params() { return params_; }
  const std::vector<float>& params() const { return params_; }
  const float* log_std() const { return params_.data() + layout_.log_std; }

 private:
  ActorCriticConfig config_;
  ActorCriticLayout layout_;
  std::vector<float> params_;
  ActorCriticCache<float> cache_;
  Sample sample_;
  Vec<float> value_;
};

}  // namespace set
