#pragma once
// A trained PPO actor as a deployed policy uses it: the policy file that `train --policy` writes
// (engine/lab/training/walk_train_run.h: the actor's tensors, the observation normalizer, the run config
// in the metadata) read back, and its deterministic action, the Gaussian's mean:
//   action = actor(clamp((x - mean) / (std + epsilon), +-clip))
// A value type (weights and scratch): each user holds its own copy.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "rl/elu_mlp.h"
#include "rl/running_normalizer.h"

namespace set {

class ActorPolicy {
 public:
  // Throws FormatError naming the file for: not a policy file (its "format"), metadata that does
  // not parse or disagrees with the tensors, a missing, extra or misshapen tensor, a non-finite weight.
  static ActorPolicy load(const std::filesystem::path& file);

  int obs_dim() const { return net_.in(); }
  int act_dim() const { return net_.out(); }
  // The training run's config (RlWalkConfig's JSON: "trainer", "env", ...), its iteration.
  const nlohmann::json& run_config() const { return run_config_; }
  int iteration() const { return iteration_; }
  const std::string& source() const { return source_; }

  // The mean action for one observation (obs_dim) into action (act_dim).
  void act(std::span<const float> obs, std::span<float> action);

 private:
  EluMlp net_;
  std::vector<float> params_;
  RunningNormalizer normalizer_;
  bool normalized_ = true;
  nlohmann::json run_config_;
  int iteration_ = 0;
  std::string source_;
  std::vector<float> input_;
  EluMlpCache<float> cache_;
};

}  // namespace set
