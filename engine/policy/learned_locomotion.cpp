#include "engine/policy/learned_locomotion.h"

#include <algorithm>
#include <cmath>

namespace set {

LearnedLocomotion::LearnedLocomotion(const PolicyConfig& config, const LearnedWalk& walk)
    : actor_(walk.actor),
      input_(walk.io),
      stand_(uniform_pose(config.stand_pose)),
      period_(1.0 / walk.policy_hz),
      obs_(walk.io.input_dim()),
      action_(kNumJoints) {
  held_ = joint_pose_targets(stand_, walk.io.kp, walk.io.kd);
}

void LearnedLocomotion::enter(const RobotView& view) {
  (void)view;
  input_.reset();
  ticks_until_act_ = 0;
}

JointTargets LearnedLocomotion::run(const PolicyTick& tick) {
  command_ = tick.command;
  if (ticks_until_act_ <= 0) {
    input_.write(tick.o, {command_.vx, command_.vy, command_.yaw_rate}, tick.estimate, obs_);
    actor_.act(obs_, action_);
    held_ = input_.targets(action_, stand_);
    ticks_until_act_ = std::max(1, static_cast<int>(std::lround(period_ / tick.dt)));
  }
  --ticks_until_act_;
  return held_;
}

}  // namespace set
