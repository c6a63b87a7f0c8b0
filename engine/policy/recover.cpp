#include "engine/policy/recover.h"

#include <algorithm>
#include <cmath>
#include <numbers>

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

double wrapped(double angle) { return std::remainder(angle, 2 * std::numbers::pi); }

}  // namespace

void Recover::begin(Phase phase, const RobotView& view, double now) {
  phase_ = phase;
  phase_start_ = now;
  still_for_ = 0;
  from_ = measured(view);
}

void Recover::enter(const RobotView& view) {
  attempts_ = 0;
  begin(Phase::Fold, view, 0.0);
}

void Recover::decide(const RobotView& view, double now) {
  const RecoverConfig& c = config_;
  if (view.upright >= c.stand_up_cos) {
    begin(Phase::Done, view, now);
    return;
  }
  // Gravity's body-y says which side is nearer the ground (+y: the left side); on the back
  // either side rolls the robot onto the other one.
  bool left_low = view.gravity.y() > 0;
  bool push_left = c.push_low_side ? left_low : !left_low;
  // A roll from the same side that left the body where it was (legs tangled, wedged on a
  // thigh): this time the other side pushes.
  if (attempts_ > 0 && push_left == push_left_ && std::abs(wrapped(view.roll - attempt_roll_)) < c.stuck_roll)
    push_left = !push_left;
  push_left_ = push_left;
  attempt_roll_ = view.roll;
  ++attempts_;
  begin(Phase::Reach, view, now);
}

JointTargets Recover::run(const PolicyTick& tick) {
  const RobotView& view = tick.view;
  const RecoverConfig& c = config_;
  const double now = tick.time_in_state;
  double t = now - phase_start_;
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
      if (t >= c.fold_time) begin(Phase::Hold, view, now);
      return ramp(fold, c.fold_time);
    case Phase::Hold: {
      // Decide once the body has lain still a moment (a roll decided while still tumbling goes
      // the wrong way), or after hold_max whatever it does.
      still_for_ = view.omega.norm() < c.still_rate ? still_for_ + tick.dt : 0.0;
      auto targets = ramp(fold, 0.1);
      if (still_for_ >= c.still_time || t >= c.hold_max) decide(view, now);
      return targets;
    }
    case Phase::Reach:
      if (t >= c.reach_time) begin(Phase::Snap, view, now);
      return ramp(sided_pose(push_left_, c.push_reach, c.other_reach), 0.8 * c.reach_time);
    case Phase::Snap:
      if (t >= c.snap_ramp + c.snap_hold) {
        begin(Phase::Settle, view, now);
        catching_ = false;
      }
      return ramp(sided_pose(push_left_, c.push_snap, c.other_snap), c.snap_ramp);
    case Phase::Settle: {
      if (t >= c.settle_time) {
        begin(Phase::Hold, view, now);
        return ramp(fold, 0.1);
      }
      // The pushing side folds; once the body rolls through upright fast enough to go on over,
      // the other side (the one it now rolls towards) spreads its legs to catch it.
      double roll_rate = view.omega.x();
      bool towards_other = push_left_ ? roll_rate > 0 : roll_rate < 0;
      if (c.catch_overshoot && !catching_ && towards_other && std::abs(view.roll) < c.catch_roll &&
          std::abs(roll_rate) > c.catch_rate)
        catching_ = true;
      if (catching_) return ramp(sided_pose(push_left_, c.fold_pose, c.catch_pose), 0.5 * c.settle_time);
      return ramp(fold, 0.7 * c.settle_time);
    }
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
