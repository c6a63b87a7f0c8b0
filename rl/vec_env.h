#pragma once
// The environment a PPO trainer steps: one instance per parallel env, each owning its state and
// its randomness (drawn from the seed its reset gets), so that N envs stepped on any number of
// threads give the same run. Observations are raw (the trainer normalizes them); actions are the
// policy's raw samples (clip or scale them inside step()).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>

namespace set {

struct StepOutcome {
  float reward = 0;
  bool done = false;       // terminal (a fall): the value after it is 0
  bool truncated = false;  // time limit: the episode could have gone on, so its value is bootstrapped
};

class Environment {
 public:
  virtual ~Environment() = default;
  virtual int obs_dim() const = 0;
  virtual int act_dim() const = 0;
  // Starts an episode drawn from seed; writes its first observation (obs_dim) into obs.
  virtual void reset(uint64_t seed, std::span<float> obs) = 0;
  // Applies action (act_dim); writes the next observation into obs. After done or truncated, obs is
  // the episode's final observation and the trainer calls reset() before the next step.
  virtual StepOutcome step(std::span<const float> action, std::span<float> obs) = 0;

  // The env's whole mid-episode state (its Rng included), for checkpoints that resume a run
  // bit-identically; load_state(save_state()) must continue exactly as the env would have. An env
  // without them trains, but a trainer checkpoint throws std::logic_error naming it.
  virtual nlohmann::json save_state() const { throw std::logic_error(name() + " cannot save its state"); }
  virtual void load_state(const nlohmann::json&) { throw std::logic_error(name() + " cannot load a state"); }
  virtual std::string name() const { return "environment"; }
};

}  // namespace set
