#include "rl/ppo.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>

#include "common/config_reader.h"
#include "common/json_text.h"
#include "rl/gae.h"

namespace set {

nlohmann::json PpoConfig::to_json() const {
  return {{"clip", loss.clip},
          {"value_loss_coef", loss.value_coef},
          {"clipped_value_loss", loss.clipped_value_loss},
          {"entropy_coef", loss.entropy_coef},
          {"epochs", epochs},
          {"minibatches", minibatches},
          {"learning_rate", learning_rate},
          {"schedule", schedule},
          {"desired_kl", desired_kl},
          {"min_learning_rate", min_learning_rate},
          {"max_learning_rate", max_learning_rate},
          {"gamma", gamma},
          {"lambda", lambda},
          {"max_grad_norm", max_grad_norm},
          {"steps_per_env", steps_per_env},
          {"advantage_normalization", advantage_normalization},
          {"adam_beta1", adam_beta1},
          {"adam_beta2", adam_beta2},
          {"adam_eps", adam_eps}};
}

bool PpoConfig::operator==(const PpoConfig& o) const { return to_json() == o.to_json(); }

PpoConfig read_ppo_config(ConfigReader& r) {
  PpoConfig c;
  r.read("clip", c.loss.clip, 1e-3, 1.0);
  r.read("value_loss_coef", c.loss.value_coef, 0.0, 100.0);
  r.read("clipped_value_loss", c.loss.clipped_value_loss);
  r.read("entropy_coef", c.loss.entropy_coef, 0.0, 1.0);
  r.read("epochs", c.epochs, 1, 100);
  r.read("minibatches", c.minibatches, 1, 4096);
  r.read("schedule", c.schedule, {"adaptive", "fixed"});
  r.read("min_learning_rate", c.min_learning_rate, 1e-8, 1.0);
  r.read("max_learning_rate", c.max_learning_rate, c.min_learning_rate, 1.0);
  r.read("learning_rate", c.learning_rate, c.min_learning_rate, c.max_learning_rate);
  r.read("desired_kl", c.desired_kl, 1e-6, 10.0);
  r.read("gamma", c.gamma, 0.0, 1.0);
  r.read("lambda", c.lambda, 0.0, 1.0);
  r.read("max_grad_norm", c.max_grad_norm, 0.0, 1e6);
  r.read("steps_per_env", c.steps_per_env, 1, 100000);
  r.read("advantage_normalization", c.advantage_normalization, {"minibatch", "batch", "none"});
  r.read("adam_beta1", c.adam_beta1, 0.0, 0.999999);
  r.read("adam_beta2", c.adam_beta2, 0.0, 0.999999);
  r.read("adam_eps", c.adam_eps, 1e-12, 1.0);
  return c;
}

PpoConfig parse_ppo_config(const nlohmann::json& json, const std::string& file) {
  ConfigReader r(json, file);
  PpoConfig c = read_ppo_config(r);
  r.finish();
  return c;
}

PpoConfig read_ppo_config_file(const std::filesystem::path& file) {
  ConfigReader r = ConfigReader::from_file(file);
  PpoConfig c = read_ppo_config(r);
  r.finish();
  return c;
}

PpoRollout::PpoRollout(int T, int N, int obs_dim_, int act_dim_)
    : steps(T),
      envs(N),
      obs_dim(obs_dim_),
      act_dim(act_dim_),
      obs(static_cast<size_t>(T) * N * obs_dim_),
      actions(static_cast<size_t>(T) * N * act_dim_),
      means(actions.size()),
      log_probs(static_cast<size_t>(T) * N),
      values(log_probs.size()),
      rewards(log_probs.size()),
      done(log_probs.size()),
      truncated(log_probs.size()),
      final_values(log_probs.size()),
      last_values(N),
      log_std(act_dim_),
      advantages(log_probs.size()),
      returns(log_probs.size()) {}

void normalize_advantages(float* a, size_t n) {
  if (n == 0) return;
  double mean = 0;
  for (size_t i = 0; i < n; ++i) mean += a[i];
  mean /= static_cast<double>(n);
  double ss = 0;
  for (size_t i = 0; i < n; ++i) ss += (a[i] - mean) * (a[i] - mean);
  const double std = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1)) : 0.0;
  const double inv = 1.0 / (std + 1e-8);
  for (size_t i = 0; i < n; ++i) a[i] = static_cast<float>((a[i] - mean) * inv);
}

namespace {
AdamWConfig adam_config(const PpoConfig& c) {
  AdamWConfig a;
  a.beta1 = c.adam_beta1;
  a.beta2 = c.adam_beta2;
  a.eps = c.adam_eps;
  a.weight_decay = 0.0;
  return a;
}
}  // namespace

Ppo::Ppo(const PpoConfig& config, ActorCritic& model, uint64_t seed)
    : config_(config),
      model_(model),
      adam_(model.layout().params, adam_config(config)),
      rng_(derive_seed("ppo-minibatches", seed, 0)),
      learning_rate_(config.learning_rate),
      grad_(model.layout().params.total()) {}

PpoStats Ppo::update(PpoRollout& R) {
  const int rows = R.rows(), O = R.obs_dim, A = R.act_dim;
  GaeRollout g{R.steps,
               R.envs,
               R.rewards.data(),
               R.values.data(),
               R.done.data(),
               R.truncated.data(),
               R.final_values.data(),
               R.last_values.data()};
  compute_gae(g, config_.gamma, config_.lambda, R.advantages.data(), R.returns.data());
  std::vector<float> advantages = R.advantages;
  if (config_.advantage_normalization == "batch") normalize_advantages(advantages.data(), advantages.size());

  const int K = std::min(config_.minibatches, rows);
  order_.resize(rows);
  PpoStats stats;
  int steps = 0;
  const ActorCriticLayout& L = model_.layout();
  for (int epoch = 0; epoch < config_.epochs; ++epoch) {
    std::iota(order_.begin(), order_.end(), 0);
    for (int i = rows - 1; i > 0; --i) std::swap(order_[i], order_[rng_.index(i + 1)]);  // Fisher-Yates
    for (int k = 0; k < K; ++k) {
      const int begin = static_cast<int>(static_cast<long>(k) * rows / K);
      const int end = static_cast<int>(static_cast<long>(k + 1) * rows / K);
      const int B = end - begin;
      obs_.resize(static_cast<size_t>(B) * O);
      actions_.resize(static_cast<size_t>(B) * A);
      means_.resize(static_cast<size_t>(B) * A);
      log_probs_.resize(B);
      values_.resize(B);
      advantages_.resize(B);
      returns_.resize(B);
      for (int b = 0; b < B; ++b) {
        const size_t r = static_cast<size_t>(order_[begin + b]);
        std::copy_n(R.obs.data() + r * O, O, obs_.data() + static_cast<size_t>(b) * O);
        std::copy_n(R.actions.data() + r * A, A, actions_.data() + static_cast<size_t>(b) * A);
        std::copy_n(R.means.data() + r * A, A, means_.data() + static_cast<size_t>(b) * A);
        log_probs_[b] = R.log_probs[r];
        values_[b] = R.values[r];
        advantages_[b] = advantages[r];
        returns_[b] = R.returns[r];
      }
      if (config_.advantage_normalization == "minibatch") normalize_advantages(advantages_.data(), B);
      PpoMinibatch<float> mb{B,
                             obs_.data(),
                             actions_.data(),
                             log_probs_.data(),
                             values_.data(),
                             means_.data(),
                             R.log_std.data(),
                             advantages_.data(),
                             returns_.data()};
      std::fill(grad_.begin(), grad_.end(), 0.f);
      const PpoLossTerms<float> terms = ppo_loss(config_.loss, L, model_.params().data(), mb, cache_, grad_.data());
      if (config_.schedule == "adaptive") {
        if (terms.kl > 2.0 * config_.desired_kl)
          learning_rate_ = std::max(config_.min_learning_rate, learning_rate_ / 1.5);
        else if (terms.kl < 0.5 * config_.desired_kl && terms.kl > 0.0)
          learning_rate_ = std::min(config_.max_learning_rate, learning_rate_ * 1.5);
      }
      stats.grad_norm += clip_global_norm(grad_.data(), grad_.size(), config_.max_grad_norm);
      adam_.step(model_.params().data(), grad_.data(), learning_rate_);
      stats.kl += terms.kl;
      stats.surrogate += terms.surrogate;
      stats.value_loss += terms.value_loss;
      stats.entropy += terms.entropy;
      stats.clip_fraction += terms.clip_fraction;
      ++steps;
    }
  }
  if (steps > 0) {
    stats.kl /= steps;
    stats.surrogate /= steps;
    stats.value_loss /= steps;
    stats.entropy /= steps;
    stats.clip_fraction /= steps;
    stats.grad_norm /= steps;
  }
  stats.learning_rate = learning_rate_;
  return stats;
}

}  // namespace set
