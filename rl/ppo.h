#pragma once
// Proximal policy optimization, the update half: given a rollout (T steps x N envs, time-major),
// GAE, then `epochs` passes over `minibatches` shuffled minibatches, each one AdamW step (weight
// decay 0, i.e. Adam) on the clipped PPO loss with the global gradient norm clipped. The
// learning rate follows rsl_rl's adaptive schedule: on each minibatch, before its step, the mean
// KL(pi_old || pi) sets lr /= 1.5 above 2 desired_kl and lr *= 1.5 below desired_kl / 2, within
// [min_learning_rate, max_learning_rate]. Single-threaded, so a run is bit-identical for a seed.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/random.h"
#include "rl/actor_critic.h"
#include "rl/ppo_loss.h"
#include "estimator/nn/adamw.h"

namespace set {

// Defaults: rsl_rl's LeggedRobotCfgPPO.
struct PpoConfig {
  PpoLossConfig loss;  // clip 0.2, value_coef 1.0 (clipped), entropy_coef 0.01
  int epochs = 5;
  int minibatches = 4;
  double learning_rate = 1e-3;        // the initial one under "adaptive"
  std::string schedule = "adaptive";  // "adaptive" or "fixed"
  double desired_kl = 0.01;
  double min_learning_rate = 1e-5;
  double max_learning_rate = 1e-2;
  double gamma = 0.99;
  double lambda = 0.95;
  double max_grad_norm = 1.0;                         // 0 = no clipping
  int steps_per_env = 24;                             // T, rollout steps per env per iteration
  std::string advantage_normalization = "minibatch";  // "minibatch", "batch" or "none"
  double adam_beta1 = 0.9, adam_beta2 = 0.999, adam_eps = 1e-8;

  nlohmann::json to_json() const;
  bool operator==(const PpoConfig&) const;
};

// Every key of to_json() is required and checked against its range; unknown keys are errors
// (ConfigError "<file>: key \"...\": ..."). The reader's object is left to the caller to finish.
class ConfigReader;
PpoConfig read_ppo_config(ConfigReader& reader);
PpoConfig parse_ppo_config(const nlohmann::json& json, const std::string& file);
PpoConfig read_ppo_config_file(const std::filesystem::path& file);

// One iteration's data, time-major (row t * N + e), filled by the trainer.
struct PpoRollout {
  PpoRollout(int steps, int envs, int obs_dim, int act_dim);
  int steps, envs, obs_dim, act_dim;
  int rows() const { return steps * envs; }
  std::vector<float> obs;           // (T N, obs_dim), normalized as the policy saw them
  std::vector<float> actions;       // (T N, act_dim)
  std::vector<float> means;         // (T N, act_dim): the policy's mean, for the KL
  std::vector<float> log_probs;     // (T N)
  std::vector<float> values;        // (T N)
  std::vector<float> rewards;       // (T N)
  std::vector<uint8_t> done;        // (T N)
  std::vector<uint8_t> truncated;   // (T N)
  std::vector<float> final_values;  // (T N): V of the final observation where truncated, else 0
  std::vector<float> last_values;   // (N): V of the observation after the last step
  std::vector<float> log_std;       // (act_dim): the policy's during the rollout
  std::vector<float> advantages;    // (T N): filled by the update (GAE)
  std::vector<float> returns;       // (T N)
};

struct PpoStats {
  double kl = 0;         // mean over minibatches
  double surrogate = 0;  // mean over minibatches
  double value_loss = 0;
  double entropy = 0;
  double clip_fraction = 0;
  double grad_norm = 0;      // mean, before clipping
  double learning_rate = 0;  // after the update
};

class Ppo {
 public:
  // The model must outlive the Ppo. seed: the minibatch shuffles.
  Ppo(const PpoConfig& config, ActorCritic& model, uint64_t seed);
  Ppo(const Ppo&) = delete;
  Ppo& operator=(const Ppo&) = delete;
  // GAE into rollout.advantages and .returns, then the epochs of minibatch steps on the model.
  PpoStats update(PpoRollout& rollout);

  const PpoConfig& config() const { return config_; }
  double learning_rate() const { return learning_rate_; }
  // For checkpoints: the whole state besides the model.
  void set_learning_rate(double lr) { learning_rate_ = lr; }
  AdamW& optimizer() { return adam_; }
  const AdamW& optimizer() const { return adam_; }
  Rng& shuffle_rng() { return rng_; }
  const Rng& shuffle_rng() const { return rng_; }

 private:
  PpoConfig config_;
  ActorCritic& model_;
  AdamW adam_;
  Rng rng_;
  double learning_rate_;
  std::vector<int> order_;
  std::vector<float> grad_;
  // The gathered minibatch.
  std::vector<float> obs_, actions_, means_, log_probs_, values_, advantages_, returns_;
  ActorCriticCache<float> cache_;
};

// (x - mean) / (std + 1e-8) in place, std the unbiased sample deviation (as torch.std).
void normalize_advantages(float* advantages, size_t count);

}  // namespace set
