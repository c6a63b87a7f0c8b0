#include "engine/policy/recover.h"

#include <algorithm>
#include <cmath>

namespace set {

namespace {
constexpr std::array<double, 3> kFold{0.0, 1.38, -2.5};
constexpr double kFoldTime = 0.8, kRollTime = 0.6, kSettleTime = 0.6;
constexpr std::array<double, 3> kKp{60, 80, 60}, kKd{2.5, 2.0, 1.5};

std::array<double, kNumJoints> measured(const RobotView& view) {
  std::array<double, kNumJoints> q{};
  for (int leg = 0; leg < kNumLegs; ++leg)
    for (int j = 0; j < 3; ++j) q[3 * leg + j] = view.q[leg][j];
  return q;
}

// Legs on the side that is up swing over the top to push the robot over (an "elbow swing").
std::array<double, kNumJoints> roll_pose(int direction) {
  std::array<double, kNumJoints> q = uniform_pose(kFold);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    bool left = leg == 1 || leg == 3;
    bool pushing = (direction > 0) == left;
    if (pushing) {
      q[3 * leg] = left ? 0.68 : -0.68;
      q[3 * leg + 1] = -0.9;
      q[3 * leg + 2] = -0.6;
    } else {
      q[3 * leg] = left ? -0.6 : 0.6;
    }
  }
  return q;
}
}  // namespace

void Recover::begin(Phase phase, const RobotView& view, double now) {
  phase_ = phase;
  phase_start_ = now;
  from_ = measured(view);
}

void Recover::enter(const RobotView& view) { begin(Phase::Fold, view, 0.0); }

JointTargets Recover::run(const PolicyTick& tick) {
  const RobotView& view = tick.view;
  double t = tick.time_in_state - phase_start_;
  auto ramp = [&](const std::array<double, kNumJoints>& goal, double duration) {
    double s = std::clamp(t / duration, 0.0, 1.0);
    s = s * s * (3 - 2 * s);
    std::array<double, kNumJoints> pose{};
    for (int k = 0; k < kNumJoints; ++k) pose[k] = from_[k] + s * (goal[k] - from_[k]);
    return joint_pose_targets(pose, kKp, kKd);
  };
  switch (phase_) {
    case Phase::Fold:
      if (t >= kFoldTime + 0.3) {
        if (view.upright < 0.5) {
          // Roll towards the side the robot already leans to: gravity's body-y tells which.
          roll_direction_ = view.gravity.y() > 0 ? 1 : -1;
          begin(Phase::RollOver, view, tick.time_in_state);
        } else {
          begin(Phase::Done, view, tick.time_in_state);
        }
      }
      return ramp(uniform_pose(kFold), kFoldTime);
    case Phase::RollOver:
      if (t >= kRollTime) begin(Phase::Settle, view, tick.time_in_state);
      return ramp(roll_pose(roll_direction_), kRollTime * 0.5);
    case Phase::Settle:
      if (t >= kSettleTime) begin(Phase::Fold, view, tick.time_in_state);
      return ramp(uniform_pose(kFold), kSettleTime * 0.7);
    case Phase::Done:
      break;
  }
  return joint_pose_targets(uniform_pose(kFold), kKp, kKd);
}

std::optional<StateId> Recover::next(const PolicyTick&) const {
  if (phase_ == Phase::Done) return StateId::StandUp;
  return std::nullopt;
}

}  // namespace set
