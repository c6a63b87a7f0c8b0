#pragma once
// What a learned walking policy reads and how its action moves the joints: the one rule shared by
// the training env (engine/lab/rl/walk_env.h) and the deployed policy (learned_locomotion.h).
//
//   input    by the observation set, each followed by the last clamped action when last_action:
//              ground_true  o (47) + o' (4: h, vx, vy, vz): the truth in training, the driving
//                           estimate at deployment                           63 with the action
//              blind        o (47)                                           59
//              implicit     the last `history` o, oldest first (20 x 47)      952
//            o's cmd entries hold the commanded vx, vy, yaw rate; jump height and jump signal 0.
//   action   12 raw values a; q* = stand pose + action_scale * clamp(a, +-action_clip), held with
//            fixed PD gains (kp, kd per joint kind); the actuator model applies the randomized
//            gains, the torque clamp and the torque-speed curve.
#include <array>
#include <deque>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/policy/joint_targets.h"
#include "estimator/types.h"

namespace set {

class ConfigReader;

enum class WalkObservations { GroundTrue, Blind, Implicit };
std::string walk_observations_name(WalkObservations set);
const std::vector<std::string>& walk_observation_names();  // ground_true, blind, implicit
std::optional<WalkObservations> walk_observations_from_name(const std::string& name);

struct WalkPolicyIo {
  WalkObservations observations = WalkObservations::GroundTrue;
  int history = 20;  // implicit: o's stacked
  bool last_action = true;
  double action_scale = 0.25;            // rad per unit of action
  double action_clip = 10.0;             // |a| at most, before scaling
  std::array<double, 3> kp{40, 40, 40};  // N·m/rad: abad, hip, knee (20 sags 6 cm onto the calves)
  std::array<double, 3> kd{1, 1, 1};     // N·m·s/rad

  int input_dim() const;
  bool reads_privileged() const { return observations == WalkObservations::GroundTrue; }
};

// The keys observations, history, last_action, action_scale, action_clip, kp, kd (the rest of the
// reader's object is the caller's).
WalkPolicyIo read_walk_policy_io(ConfigReader& reader);
void write_walk_policy_io(const WalkPolicyIo& io, nlohmann::json& out);

// The policy's side of one episode: the observation history and the last action.
class WalkPolicyInput {
 public:
  explicit WalkPolicyInput(const WalkPolicyIo& io) : io_(io) {}

  // A new episode: no history, last action 0.
  void reset();
  // The input (io.input_dim()) for o, whose cmd entries become command (vx, vy, yaw rate) and
  // jump entries 0, and o' (read by ground_true only). Implicit appends o to the history (the
  // first o of an episode stands in for the ticks before it).
  void write(const Observation& o, const std::array<double, 3>& command, const Privileged& privileged,
             std::span<float> out);
  // The targets of action (act_dim 12) about stand; the clamped action becomes the last action
  // (a non-finite entry counts as 0).
  JointTargets targets(std::span<const float> action, const std::array<double, kNumJoints>& stand);

  const std::array<double, kNumJoints>& last_action() const { return last_action_; }
  const std::deque<std::array<float, kObsDim>>& history() const { return history_; }
  // Restoring a checkpoint: history must hold io.history rows for implicit (else any).
  void restore(const std::array<double, kNumJoints>& last_action, std::deque<std::array<float, kObsDim>> history);

 private:
  WalkPolicyIo io_;
  std::array<double, kNumJoints> last_action_{};
  std::deque<std::array<float, kObsDim>> history_;  // implicit only
};

}  // namespace set
