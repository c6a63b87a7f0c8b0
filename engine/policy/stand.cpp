#include "engine/policy/stand.h"

namespace set {

JointTargets Stand::run(const PolicyTick& tick) {
  BodyTarget target;
  target.height = config_.stand.h_walk;
  auto forces = balance_.foot_forces(tick.view, target, {true, true, true, true});
  JointTargets t = joint_pose_targets(uniform_pose(config_.stand_pose), {20, 20, 20}, config_.locomotion.stance_kd);
  t.tau_ff = BalanceController::joint_torques(tick.view, forces);
  return t;
}

std::optional<StateId> Stand::next(const PolicyTick& tick) const {
  if (tick.time_in_state >= config_.stand.stand_settle_time) return StateId::Locomotion;
  return std::nullopt;
}

}  // namespace set
