#include "rl/ppo_trainer.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "common/config_reader.h"
#include "common/json_text.h"
#include "common/parallel_for.h"

namespace set {

nlohmann::json PpoTrainerConfig::to_json() const {
  return {{"ppo", ppo.to_json()},
          {"actor_hidden", actor_hidden},
          {"critic_hidden", critic_hidden},
          {"init_std", init_std},
          {"num_envs", num_envs},
          {"threads", threads},
          {"seed", seed},
          {"normalize_observations", normalize_observations},
          {"obs_clip", obs_clip},
          {"stats_window", stats_window}};
}

namespace {
std::vector<int> read_widths(ConfigReader& r, const std::string& key) {
  std::vector<int> out;
  for (double w : r.number_list(key, 1, 8192)) {
    if (w != std::floor(w)) r.fail(key, "layer widths must be integers");
    out.push_back(static_cast<int>(w));
  }
  if (out.empty() || out.size() > 16) r.fail(key, "expected 1 to 16 hidden layer widths");
  return out;
}
}  // namespace

PpoTrainerConfig parse_ppo_trainer_config(const nlohmann::json& json, const std::string& file) {
  ConfigReader r(json, file);
  PpoTrainerConfig c;
  c.ppo = r.section("ppo", [](ConfigReader& p) { return read_ppo_config(p); });
  c.actor_hidden = read_widths(r, "actor_hidden");
  c.critic_hidden = read_widths(r, "critic_hidden");
  r.read("init_std", c.init_std, 1e-3, 100.0);
  r.read("num_envs", c.num_envs, 1, 65536);
  r.read("threads", c.threads, 1, 256);
  r.read("seed", c.seed, 0, 2'000'000'000);
  r.read("normalize_observations", c.normalize_observations);
  r.read("obs_clip", c.obs_clip, 0.1, 1e6);
  r.read("stats_window", c.stats_window, 1, 1'000'000);
  r.finish();
  return c;
}

PpoTrainerConfig read_ppo_trainer_config(const std::filesystem::path& file) {
  ConfigReader probe = ConfigReader::from_file(file);  // file-named errors for a missing file or bad JSON
  std::ifstream in(file);
  return parse_ppo_trainer_config(parse_json(in), file.string());
}

std::string format_iteration_stats(const IterationStats& s) {
  char line[512];
  std::snprintf(line, sizeof line,
                "iteration %d  steps %lld  return %.3f  length %.1f  episodes %d  reward/step %.4f  kl %.4f  "
                "surrogate %.4f  value %.4f  entropy %.3f  clip %.3f  lr %.2e  std %.3f  %.0f steps/s",
                s.iteration, s.env_steps, s.mean_episode_return, s.mean_episode_length, s.episodes_finished,
                s.mean_reward, s.ppo.kl, s.ppo.surrogate, s.ppo.value_loss, s.ppo.entropy, s.ppo.clip_fraction,
                s.ppo.learning_rate, s.action_std, s.steps_per_second);
  return line;
}

namespace {
std::unique_ptr<Environment> first_env(const EnvironmentFactory& make_env) {
  auto env = make_env(0);
  if (!env) throw std::invalid_argument("PpoTrainer: the environment factory returned no environment");
  return env;
}

ActorCriticConfig model_config(const PpoTrainerConfig& c, const Environment& env) {
  ActorCriticConfig m;
  m.obs_dim = env.obs_dim();
  m.act_dim = env.act_dim();
  m.actor_hidden = c.actor_hidden;
  m.critic_hidden = c.critic_hidden;
  m.init_std = c.init_std;
  return m;
}
}  // namespace

PpoTrainer::PpoTrainer(const PpoTrainerConfig& config, const EnvironmentFactory& make_env)
    : config_(config),
      envs_([&] {
        std::vector<std::unique_ptr<Environment>> envs;
        envs.push_back(first_env(make_env));
        return envs;
      }()),
      obs_dim_(envs_[0]->obs_dim()),
      act_dim_(envs_[0]->act_dim()),
      model_(model_config(config, *envs_[0]), derive_seed("ppo-model", config.seed, 0)),
      ppo_(config.ppo, model_, config.seed),
      normalizer_(obs_dim_, config.obs_clip),
      rollout_(config.ppo.steps_per_env, config.num_envs, obs_dim_, act_dim_) {
  const int N = config_.num_envs;
  for (int e = 1; e < N; ++e) {
    envs_.push_back(make_env(e));
    if (!envs_[e] || envs_[e]->obs_dim() != obs_dim_ || envs_[e]->act_dim() != act_dim_)
      throw std::invalid_argument("PpoTrainer: environment " + std::to_string(e) +
                                  " is missing or differs in obs_dim or act_dim from environment 0");
  }
  for (int e = 0; e < N; ++e) action_rngs_.emplace_back(derive_seed("ppo-actions", config_.seed, e));
  episodes_started_.assign(N, 0);
  episode_return_.assign(N, 0.0);
  episode_length_.assign(N, 0);
  obs_.resize(static_cast<size_t>(N) * obs_dim_);
  norm_obs_.resize(obs_.size());
  next_obs_.resize(obs_.size());
  final_obs_.resize(obs_.size());
  final_norm_.resize(obs_.size());
  outcomes_.resize(N);
  for (int e = 0; e < N; ++e)
    envs_[e]->reset(episode_seed(e, episodes_started_[e]++),
                    std::span<float>(obs_.data() + static_cast<size_t>(e) * obs_dim_, obs_dim_));
}

uint64_t PpoTrainer::episode_seed(int env, uint64_t episode) const {
  return derive_seed("ppo-episode", derive_seed("ppo-env", config_.seed, env), episode);
}

void PpoTrainer::normalize(const float* raw, int rows, float* out, bool update) {
  if (!config_.normalize_observations) {
    std::copy_n(raw, static_cast<size_t>(rows) * obs_dim_, out);
    return;
  }
  if (update) normalizer_.update(raw, rows);
  normalizer_.normalize(raw, rows, out);
}

const RowMat<float>& PpoTrainer::deterministic_action(const float* raw_obs, int batch) {
  std::vector<float> norm(static_cast<size_t>(batch) * obs_dim_);
  normalize(raw_obs, batch, norm.data(), false);
  return model_.mean_action(norm.data(), batch);
}

IterationStats PpoTrainer::run_iteration() {
  const auto start = std::chrono::steady_clock::now();
  const int N = config_.num_envs, T = config_.ppo.steps_per_env, O = obs_dim_, A = act_dim_;
  IterationStats stats;
  double reward_sum = 0;
  for (int t = 0; t < T; ++t) {
    const size_t row0 = static_cast<size_t>(t) * N;
    normalize(obs_.data(), N, norm_obs_.data(), true);
    const ActorCritic::Sample& s = model_.act(norm_obs_.data(), N, action_rngs_.data());
    std::copy(norm_obs_.begin(), norm_obs_.end(), rollout_.obs.begin() + row0 * O);
    std::copy_n(s.action.data(), static_cast<size_t>(N) * A, rollout_.actions.begin() + row0 * A);
    std::copy_n(s.mean.data(), static_cast<size_t>(N) * A, rollout_.means.begin() + row0 * A);
    std::copy_n(s.log_prob.data(), N, rollout_.log_probs.begin() + row0);
    std::copy_n(s.value.data(), N, rollout_.values.begin() + row0);

    auto step_env = [&](int e) {
      const size_t o = static_cast<size_t>(e) * O;
      std::span<float> next(next_obs_.data() + o, O);
      outcomes_[e] = envs_[e]->step(std::span<const float>(s.action.data() + static_cast<size_t>(e) * A, A), next);
      if (outcomes_[e].done || outcomes_[e].truncated) {
        std::copy(next.begin(), next.end(), final_obs_.begin() + o);
        envs_[e]->reset(episode_seed(e, episodes_started_[e]++), next);
      }
    };
    if (config_.threads <= 1) {
      for (int e = 0; e < N; ++e) step_env(e);
    } else {
      parallel_for(N, config_.threads, step_env);
    }

    int bootstrap = 0;  // truncated, not done: V(final observation) needed
    for (int e = 0; e < N; ++e) {
      const StepOutcome& out = outcomes_[e];
      rollout_.rewards[row0 + e] = out.reward;
      rollout_.done[row0 + e] = out.done;
      rollout_.truncated[row0 + e] = out.truncated && !out.done;
      rollout_.final_values[row0 + e] = 0.f;
      reward_sum += out.reward;
      episode_return_[e] += out.reward;
      episode_length_[e] += 1;
      if (out.truncated && !out.done) {
        std::copy_n(final_obs_.begin() + static_cast<size_t>(e) * O, O,
                    final_obs_.begin() + static_cast<size_t>(bootstrap) * O);  // compacted: bootstrap <= e
        ++bootstrap;
      }
      if (out.done || out.truncated) {
        recent_returns_.push_back(episode_return_[e]);
        recent_lengths_.push_back(episode_length_[e]);
        if (static_cast<int>(recent_returns_.size()) > config_.stats_window) {
          recent_returns_.pop_front();
          recent_lengths_.pop_front();
        }
        episode_return_[e] = 0;
        episode_length_[e] = 0;
        ++stats.episodes_finished;
      }
    }
    if (bootstrap > 0) {
      normalize(final_obs_.data(), bootstrap, final_norm_.data(), false);
      const Vec<float>& v = model_.value(final_norm_.data(), bootstrap);
      int k = 0;
      for (int e = 0; e < N; ++e)
        if (rollout_.truncated[row0 + e]) rollout_.final_values[row0 + e] = v(k++);
    }
    obs_.swap(next_obs_);
  }
  normalize(obs_.data(), N, norm_obs_.data(), false);
  const Vec<float>& last = model_.value(norm_obs_.data(), N);
  std::copy_n(last.data(), N, rollout_.last_values.begin());
  std::copy_n(model_.log_std(), A, rollout_.log_std.begin());

  stats.ppo = ppo_.update(rollout_);
  ++iteration_;
  env_steps_ += static_cast<long long>(T) * N;

  stats.iteration = iteration_;
  stats.env_steps = env_steps_;
  stats.episodes_in_window = static_cast<int>(recent_returns_.size());
  for (size_t i = 0; i < recent_returns_.size(); ++i) {
    stats.mean_episode_return += recent_returns_[i];
    stats.mean_episode_length += recent_lengths_[i];
  }
  if (!recent_returns_.empty()) {
    stats.mean_episode_return /= static_cast<double>(recent_returns_.size());
    stats.mean_episode_length /= static_cast<double>(recent_returns_.size());
  }
  stats.mean_reward = reward_sum / (static_cast<double>(T) * N);
  for (int a = 0; a < A; ++a) stats.action_std += std::exp(static_cast<double>(model_.log_std()[a])) / A;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stats.steps_per_second = seconds > 0 ? static_cast<double>(T) * N / seconds : 0.0;
  return stats;
}

std::vector<IterationStats> PpoTrainer::train(int iterations, std::ostream* log) {
  std::vector<IterationStats> all;
  for (int i = 0; i < iterations; ++i) {
    all.push_back(run_iteration());
    if (log) *log << format_iteration_stats(all.back()) << std::endl;
  }
  return all;
}

}  // namespace set
