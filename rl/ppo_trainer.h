#pragma once
// PPO's outer loop: N environments stepped in parallel on a thread pool, their observations
// normalized with running statistics, a rollout of T steps each, then Ppo::update.
//
// Determinism: env e starts its k-th episode from derive_seed("ppo-episode", seed_e, k) and samples
// its actions from its own Rng; envs are stepped in parallel but everything that reads across envs
// (normalizer, policy forward, bookkeeping, the update) runs on the calling thread in env order.
// A run is therefore bit-identical for a given seed whatever the thread count.
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "rl/actor_critic.h"
#include "rl/ppo.h"
#include "rl/running_normalizer.h"
#include "rl/vec_env.h"

namespace set {

struct PpoTrainerConfig {
  PpoConfig ppo;
  std::vector<int> actor_hidden = {128, 128};
  std::vector<int> critic_hidden = {128, 128};
  double init_std = 1.0;
  int num_envs = 16;
  int threads = 1;  // env stepping only; does not change the results
  uint64_t seed = 1;
  bool normalize_observations = true;  // running mean/std, clipped to +-obs_clip
  double obs_clip = 5.0;
  int stats_window = 100;  // episodes behind the mean return and length

  nlohmann::json to_json() const;
};
// Every key required (as to_json writes them, "ppo" an object read by read_ppo_config); unknown
// keys are errors. Throws ConfigError naming the file and the key.
PpoTrainerConfig parse_ppo_trainer_config(const nlohmann::json& json, const std::string& file);
PpoTrainerConfig read_ppo_trainer_config(const std::filesystem::path& file);

struct IterationStats {
  int iteration = 0;               // iterations done, this one included
  long long env_steps = 0;         // total
  double mean_episode_return = 0;  // over the last stats_window finished episodes (0 before any)
  double mean_episode_length = 0;
  int episodes_in_window = 0;
  int episodes_finished = 0;  // in this iteration
  double mean_reward = 0;     // per step, this iteration
  double action_std = 0;      // mean exp(log_std) after the update
  PpoStats ppo;
  double steps_per_second = 0;  // env steps per wall-clock second of the iteration, update included (the one
                                // figure that is not reproducible)
};
std::string format_iteration_stats(const IterationStats& stats);  // one log line

using EnvironmentFactory = std::function<std::unique_ptr<Environment>(int index)>;

class PpoTrainer {
 public:
  // Makes num_envs environments (all with the same obs_dim and act_dim, else std::invalid_argument)
  // and starts an episode in each.
  PpoTrainer(const PpoTrainerConfig& config, const EnvironmentFactory& make_env);
  PpoTrainer(const PpoTrainer&) = delete;  // its Ppo refers to its model
  PpoTrainer& operator=(const PpoTrainer&) = delete;

  IterationStats run_iteration();
  // Runs iterations, writing format_iteration_stats to log (when given) after each.
  std::vector<IterationStats> train(int iterations, std::ostream* log = nullptr);

  const PpoTrainerConfig& config() const { return config_; }
  int iteration() const { return iteration_; }
  ActorCritic& model() { return model_; }
  const ActorCritic& model() const { return model_; }
  const RunningNormalizer& normalizer() const { return normalizer_; }
  const Ppo& ppo() const { return ppo_; }
  Environment& env(int index) { return *envs_[index]; }
  // The policy as deployed: normalizes raw obs (B, obs_dim) and returns the mean action.
  const RowMat<float>& deterministic_action(const float* raw_obs, int batch);

 private:
  friend void save_ppo_checkpoint(const PpoTrainer&, const std::filesystem::path&);
  friend void load_ppo_checkpoint(PpoTrainer&, const std::filesystem::path&);
  friend int warm_start_from_ppo_checkpoint(PpoTrainer&, const std::filesystem::path&);
  uint64_t episode_seed(int env, uint64_t episode) const;
  void normalize(const float* raw, int rows, float* out, bool update);

  PpoTrainerConfig config_;
  std::vector<std::unique_ptr<Environment>> envs_;
  int obs_dim_ = 0, act_dim_ = 0;
  ActorCritic model_;
  Ppo ppo_;
  RunningNormalizer normalizer_;
  PpoRollout rollout_;

  // Per env.
  std::vector<Rng> action_rngs_;
  std::vector<uint64_t> episodes_started_;
  std::vector<double> episode_return_;
  std::vector<int> episode_length_;
  std::vector<float> obs_;  // (N, obs_dim): raw, the observation each env is in
  std::deque<double> recent_returns_, recent_lengths_;
  int iteration_ = 0;
  long long env_steps_ = 0;

  // Scratch.
  std::vector<float> norm_obs_, next_obs_, final_obs_, final_norm_;
  std::vector<StepOutcome> outcomes_;
};

}  // namespace set
