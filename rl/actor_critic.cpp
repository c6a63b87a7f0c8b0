#include "rl/actor_critic.h"

#include <cmath>

namespace set {

namespace {
constexpr double kLog2Pi = 1.8378770664093453;  // log(2 pi)
}

nlohmann::json ActorCriticConfig::to_json() const {
  return {{"obs_dim", obs_dim},
          {"act_dim", act_dim},
          {"actor_hidden", actor_hidden},
          {"critic_hidden", critic_hidden},
          {"init_std", init_std}};
}

ActorCriticLayout make_actor_critic_layout(const ActorCriticConfig& c) {
  ActorCriticLayout L;
  L.actor = add_elu_mlp(L.params, "actor", c.obs_dim, c.actor_hidden, c.act_dim);
  L.log_std = L.params.add("actor.log_std", {c.act_dim}, false);
  L.critic = add_elu_mlp(L.params, "critic", c.obs_dim, c.critic_hidden, 1);
  return L;
}

std::vector<float> init_actor_critic_params(const ActorCriticConfig& c, uint64_t seed) {
  ActorCriticLayout L = make_actor_critic_layout(c);
  std::vector<float> w(L.params.total(), 0.f);
  Rng rng(derive_seed("actor-critic-init", seed, 0));
  auto fill = [&](const EluMlp& net, double head_scale) {
    for (int i = 0; i < net.linears(); ++i) {
      const double in = net.sizes[i];
      const double stdev = (i + 1 == net.linears() ? head_scale : 1.0) / std::sqrt(in);
      const size_t count = static_cast<size_t>(net.sizes[i]) * net.sizes[i + 1];
      for (size_t k = 0; k < count; ++k) w[net.w[i] + k] = static_cast<float>(stdev * rng.normal());
    }
  };
  fill(L.actor, 0.01);
  fill(L.critic, 1.0);
  for (int a = 0; a < c.act_dim; ++a) w[L.log_std + a] = static_cast<float>(std::log(c.init_std));
  return w;
}

template <typename T>
T gaussian_log_prob(const T* action, const T* mean, const T* log_std, int act_dim) {
  T sum = 0;
  for (int a = 0; a < act_dim; ++a) {
    const T z = (action[a] - mean[a]) * std::exp(-log_std[a]);
    sum += T(-0.5) * z * z - log_std[a] - T(0.5 * kLog2Pi);
  }
  return sum;
}

template <typename T>
T gaussian_entropy(const T* log_std, int act_dim) {
  T sum = 0;
  for (int a = 0; a < act_dim; ++a) sum += log_std[a] + T(0.5 * (1.0 + kLog2Pi));
  return sum;
}

template <typename T>
void actor_critic_forward(const ActorCriticLayout& L, const T* P, int B, const T* obs, ActorCriticCache<T>& cache) {
  elu_mlp_forward(L.actor, P, B, obs, cache.actor);
  elu_mlp_forward(L.critic, P, B, obs, cache.critic);
}

template <typename T>
void actor_critic_backward(const ActorCriticLayout& L, const T* P, int B, const T* obs, ActorCriticCache<T>& cache,
                           T* G) {
  elu_mlp_backward(L.actor, P, B, obs, cache.actor, G);
  elu_mlp_backward(L.critic, P, B, obs, cache.critic, G);
}

ActorCritic::ActorCritic(const ActorCriticConfig& config, uint64_t seed)
    : config_(config), layout_(make_actor_critic_layout(config)), params_(init_actor_critic_params(config, seed)) {}

const ActorCritic::Sample& ActorCritic::act(const float* obs, int B, Rng* rngs) {
  actor_critic_forward(layout_, params_.data(), B, obs, cache_);
  const int A = config_.act_dim;
  sample_.mean = cache_.actor.out;
  sample_.action.resize(B, A);
  sample_.log_prob.resize(B);
  sample_.value = cache_.critic.out.col(0);
  const float* log_std = this->log_std();
  for (int b = 0; b < B; ++b) {
    for (int a = 0; a < A; ++a)
      sample_.action(b, a) = sample_.mean(b, a) + std::exp(log_std[a]) * static_cast<float>(rngs[b].normal());
    sample_.log_prob(b) = gaussian_log_prob(&sample_.action(b, 0), &sample_.mean(b, 0), log_std, A);
  }
  return sample_;
}

const RowMat<float>& ActorCritic::mean_action(const float* obs, int B) {
  elu_mlp_forward(layout_.actor, params_.data(), B, obs, cache_.actor);
  return cache_.actor.out;
}

const Vec<float>& ActorCritic::value(const float* obs, int B) {
  elu_mlp_forward(layout_.critic, params_.data(), B, obs, cache_.critic);
  value_ = cache_.critic.out.col(0);
  return value_;
}

template float gaussian_log_prob<float>(const float*, const float*, const float*, int);
template double gaussian_log_prob<double>(const double*, const double*, const double*, int);
template float gaussian_entropy<float>(const float*, int);
template double gaussian_entropy<double>(const double*, int);
template void actor_critic_forward<float>(const ActorCriticLayout&, const float*, int, const float*,
                                          ActorCriticCache<float>&);
template void actor_critic_forward<double>(const ActorCriticLayout&, const double*, int, const double*,
                                           ActorCriticCache<double>&);
template void actor_critic_backward<float>(const ActorCriticLayout&, const float*, int, const float*,
                                           ActorCriticCache<float>&, float*);
template void actor_critic_backward<double>(const ActorCriticLayout&, const double*, int, const double*,
                                            ActorCriticCache<double>&, double*);

}  // namespace set
