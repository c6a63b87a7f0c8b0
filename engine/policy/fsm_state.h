#pragma once
// One controller state of the policy FSM (Cheetah-Software style): enter / run / next.
#include <array>
#include <optional>

#include "engine/policy/joint_targets.h"
#include "engine/policy/command.h"
#include "engine/policy/policy_config.h"
#include "engine/policy/robot_view.h"

namespace set {

enum class StateId { Passive, StandUp, Stand, Locomotion, Recover, Skill };
const char* state_name(StateId id);

struct PolicyTick {
  const RobotView& view;
  const Command& command;
  const ImuExtension& imu;
  double dt;             // s, policy period
  double time_in_state;  // s since enter()
  const Observation& o;  // as the view was built from (a learned policy reads it whole)
  const Privileged& estimate;  // the driving estimate ô'
};

class FsmState {
 public:
  virtual ~FsmState() = default;
  virtual StateId id() const = 0;
  virtual void enter(const RobotView& view) { (void)view; }
  virtual JointTargets run(const PolicyTick& tick) = 0;
  // The state to hand over to once this one is done; nullopt to stay.
  virtual std::optional<StateId> next(const PolicyTick& tick) const {
    (void)tick;
    return std::nullopt;
  }
  // Planned stance phase per leg: 0..1 through stance, −1 in swing (the KF's contact trust).
  virtual std::array<double, kNumLegs> stance_phase() const { return {0.5, 0.5, 0.5, 0.5}; }
};

// Joint PD towards pose (same angles every leg unless per_leg), zero feed-forward.
JointTargets joint_pose_targets(const std::array<double, kNumJoints>& pose, const std::array<double, 3>& kp,
                                const std::array<double, 3>& kd);
std::array<double, kNumJoints> uniform_pose(const std::array<double, 3>& leg_pose);

}  // namespace set
