#pragma once
// One episode of the closed loop: sim → o (+ IMU) → every estimator → policy → joint targets.
// The driver estimator's output feeds the policy; the others run in shadow on the same data.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/policy/policy.h"
#include "engine/robot/sim.h"
#include "estimator/estimator.h"

namespace set {

// What happened at one estimator tick: one telemetry row (docs/formats.md, "Telemetry CSV").
struct TelemetryRow {
  double time = 0;
  Privileged truth;
  std::vector<Privileged> estimates;  // one per estimator, in estimator order
  Command command;
  StateId state = StateId::Locomotion;
  std::array<bool, kNumLegs> contacts{};
  bool reset_triggered = false;  // the reset policy triggered since the previous row
  Observation observation;
};

// An estimator whose estimate was not finite at an estimator tick. It stays faulted until the
// episode is reset, its output held at its last finite estimate: nothing non-finite reaches the
// policy or the telemetry.
struct EstimatorFault {
  int estimator = 0;  // index in the episode's estimators
  std::string name;
  double time = 0;    // s of sim time at the tick
};

class Episode {
 public:
  // Builds the sim and the policy from the configs under engine.root; estimators are added next.
  Episode(const EngineConfig& engine, const PolicyConfig& policy);

  // Adds an estimator by name: "truth", "none" (others come from the estimator factory).
  void add_estimator(std::unique_ptr<Estimator> estimator);
  void add_builtin_estimator(const std::string& name);  // truth | none
  // truth (reads this episode's sim) or none; throws std::invalid_argument for another name.
  std::unique_ptr<Estimator> make_builtin_estimator(const std::string& name) const;
  void set_driver(int index);
  int driver() const { return driver_; }
  const std::vector<std::unique_ptr<Estimator>>& estimators() const { return estimators_; }

  void reset(uint64_t seed, InitialPose pose = InitialPose::Stand, StateId start = StateId::Locomotion);
  // Another policy from the next reset() on (call reset() before the next tick()).
  void set_policy(const PolicyConfig& config);
  // Applies at the next tick boundary; returns what was clamped ("" if nothing).
  std::string set_command(const Command& command);
  // Asks the policy for a skill aiming at height (m; nullopt: the skill's default height); "" if
  // accepted, else why not. Accepted, its height is cmd[3] of o from the next tick on.
  std::string request_skill(Skill skill, std::optional<double> height = std::nullopt);
  // One policy tick. Returns true if an estimator tick happened (a new telemetry row).
  bool tick();

  const TelemetryRow& last_row() const { return row_; }
  const Command& command() const { return command_; }
  Sim& sim() { return sim_; }
  const Sim& sim() const { return sim_; }
  Policy& policy() { return policy_; }
  const Policy& policy() const { return policy_; }
  const Privileged& driver_estimate() const { return estimate_; }
  // The simulation blew up since the last reset: the robot was put back at rest, standing, in
  // Locomotion (the clock went on). diverged_at: sim time of the first divergence, else -1.
  bool diverged() const { return diverged_at_ >= 0; }
  double diverged_at() const { return diverged_at_; }
  const std::vector<EstimatorFault>& estimator_faults() const { return faults_; }  // since reset
  bool faulted(int estimator) const { return faulted_[estimator]; }
  bool driver_faulted() const { return faulted_[driver_]; }

 private:
  Sim sim_;
  Policy policy_;
  std::vector<std::unique_ptr<Estimator>> estimators_;
  int driver_ = 0;
  Command command_;
  Privileged estimate_;
  TelemetryRow row_;
  long tick_index_ = 0;
  double diverged_at_ = -1;
  std::vector<EstimatorFault> faults_;
  std::vector<bool> faulted_;
  std::vector<Privileged> last_finite_;  // per estimator
  bool trigger_since_row_ = false;  // reset-policy triggers since the last row
};

// The policy config with the robot's numbers filled in from the engine config and model.
PolicyConfig policy_config_for(const EngineConfig& engine);

}  // namespace set
