#include "engine/policy/stand_up.h"

#include <algorithm>

namespace set {

void StandUp::enter(const RobotView& view) {
  for (int leg = 0; leg < kNumLegs; ++leg)
    for (int j = 0; j < 3; ++j) start_[3 * leg + j] = view.q[leg][j];
}

JointTargets StandUp::run(const PolicyTick& tick) {
  double s = std::clamp(tick.time_in_state / config_.stand.stand_up_time, 0.0, 1.0);
  s = s * s * (3 - 2 * s);  // smooth start and stop
  auto goal = uniform_pose(config_.stand_pose);
  std::array<double, kNumJoints> pose{};
  for (int k = 0; k < kNumJoints; ++k) pose[k] = start_[k] + s * (goal[k] - start_[k]);
  return joint_pose_targets(pose, config_.stand.joint_kp, config_.stand.joint_kd);
}

std::optional<StateId> StandUp::next(const PolicyTick& tick) const {
  if (tick.time_in_state >= config_.stand.stand_up_time) return StateId::Stand;
  return std::nullopt;
}

}  // namespace set
