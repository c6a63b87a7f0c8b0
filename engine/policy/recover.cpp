#include "engine/policy/recover.h"

#include <algorithm>
#include <cmath>

namespace set {

namespace {

std::array<double, kNumJoints> measured(const RobotView& view) {
  std::array<double, kNumJoints> q{};
  for (int leg = 0; leg < kNumLegs; ++leg)
    for (int j = 0; j < 3; ++j) q[3 * leg + j] = view.q[leg][j];
  return q;
}

bool is_left(int leg) { return leg == 1 || leg == 3; }

// One pose for the pushing side and one for the other, abad mirrored outward.
std::array<double, kNumJoints> sided_pose(bool push_left, const std::array<double, 3>& push,
                                          const std::array<double, 3>& other) {
  std::array<double, kNumJoints> q{};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const auto& p = is_left(leg) == push_left ? push : other;
    q[3 * leg] = (is_left(leg) ? 1.0 : -1.0) * p[0];
    q[3 * leg + 1] = p[1];
    q[3 * leg + 2] = p[2];
  }
  return q;
}

}  // namespace

void Recover::begin(Phase phase, const RobotView& view, double now) {
  phase_ = phase;
  phase_start_ = now;
  from_ = measured(view);
}

void Recover::enter(const RobotView& view) {
  attempts_ = 0;
  begin(Phase::Fold, view, 0.0);
}

JointTargets Recover::run(const PolicyTick& tick) {
  const RobotView& view = tick.view;
  const RecoverConfig& c = config_;
  double t = tick.time_in_state - phase_start_;
  auto ramp = [&](const std::array<double, kNumJoints>& goal, double duration) {
    double s = std::clamp(t / duration, 0.0, 1.0);
    s = s * s * (3 - 2 * s);
    std::array<double, kNumJoints> pose{};
    for (int k = 0; k < kNumJoints; ++k) pose[k] = from_[k] + s * (goal[k] - from_[k]);
    return joint_pose_targets(pose, c.kp, c.kd);
  };
  const auto fold = uniform_pose(c.fold_pose);
  switch (phase_) {
    case Phase::Fold:
      if (t >= c.fold_time + c.fold_settle) {
        if (view.upright < c.stand_up_cos) {
          // Gravity's body-y says which side is nearer the ground (+y: the left side).
          bool left_low = view.gravity.y() > 0;
          push_left_ = c.push_low_side ? left_low : !left_low;
          // After two rolls that did not work, every other try pushes from the other side: stuck
          // states (legs tangled, half on the back) get out of the same failing push.
          if (attempts_ >= 2 && attempts_ % 2 == 0) push_left_ = !push_left_;
          ++attempts_;
          begin(Phase::Reach, view, tick.time_in_state);
        } else {
          begin(Phase::Done, view, tick.time_in_state);
        }
      }
      return ramp(fold, c.fold_time);
    case Phase::Reach:
      if (t >= c.reach_time) begin(Phase::Snap, view, tick.time_in_state);
      return ramp(sided_pose(push_left_, c.push_reach, c.other_reach), 0.8 * c.reach_time);
    case Phase::Snap:
      if (t >= c.snap_ramp + c.snap_hold) begin(Phase::Settle, view, tick.time_in_state);
      return ramp(sided_pose(push_left_, c.push_snap, c.other_snap), c.snap_ramp);
    case Phase::Settle:
      if (t >= c.settle_time) begin(Phase::Fold, view, tick.time_in_state);
      return ramp(fold, 0.7 * c.settle_time);
    case Phase::Done:
      break;
  }
  return joint_pose_targets(fold, c.kp, c.kd);
}

std::optional<StateId> Recover::next(const PolicyTick&) const {
  if (phase_ == Phase::Done) return StateId::StandUp;
  return std::nullopt;
}

}  // namespace set
