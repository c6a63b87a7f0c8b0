#include "engine/policy/running_jump.h"

#include <algorithm>
#include <cmath>

#include "common/config_reader.h"
#include "common/gravity.h"
#include "engine/policy/stance_targets.h"
#include "estimator/kinematics.h"

namespace set {

JumpConfig load_jump_config(const std::filesystem::path& file) {
  return ConfigReader::load_into<JumpConfig>(file, [](ConfigReader& r, JumpConfig& c) {
    r.read("height_range", c.height_range, 0.2, 1.0);
    r.read("crouch_height", c.crouch_height, 0.1, 0.3);
    r.read("crouch_time", c.crouch_time, 0.0, 1.0);
    r.read("push_velocity_gain", c.push_velocity_gain, 0.0, 500);
    r.read("push_accel_max", c.push_accel_max, 0.0, 100);
    r.read("push_timeout", c.push_timeout, 0.01, 2.0);
    r.read("leg_extension_limit", c.leg_extension_limit, 0.1, 0.32);
    r.read("landing_foot_height", c.landing_foot_height, 0.1, 0.31);
    r.read("tuck_foot_height", c.tuck_foot_height, 0.1, 0.31);
    r.read("flight_kp", c.flight_kp, 0.0, 500);
    r.read("flight_kd", c.flight_kd, 0.0, 50);
    r.read("touchdown_compression", c.touchdown_compression, 0.0, 0.1);
    r.read("max_flight_time", c.max_flight_time, 0.1, 3.0);
    r.read("landing_time", c.landing_time, 0.0, 3.0);
    r.read("max_speed", c.max_speed, 0.0, 3.0);
  });
}

RunningJump::RunningJump(const PolicyConfig& policy, const JumpConfig& config)
    : SkillState(0.4), policy_(policy), config_(config), balance_(policy.locomotion, policy.mass) {}

const char* RunningJump::phase_name() const {
  static constexpr const char* kNames[] = {"crouch", "push", "flight", "land", "done"};  // in Phase order
  return kNames[static_cast<int>(phase_)];
}

void RunningJump::begin(Phase phase, double now) {
  phase_ = phase;
  phase_start_ = now;
}

void RunningJump::enter(const RobotView& view) {
  start(view);
  begin(Phase::Crouch, 0);
}

Eigen::Vector3d RunningJump::landing_foot(int leg) const {
  const double stance_time = policy_.locomotion.duty_walk * policy_.locomotion.gait_period;
  Eigen::Vector3d hip = hip_position(leg);
  return {hip.x() + run_velocity_.x() * stance_time / 2,
          hip.y() + (leg == 0 || leg == 2 ? -1.0 : 1.0) * LegGeometry::kAbadToHip + run_velocity_.y() * stance_time / 2,
          -config_.landing_foot_height};
}

// Stance legs push with the balance controller's forces; the others hold the landing pose.
JointTargets RunningJump::stance(const RobotView& view, const BodyTarget& target,
                                 const std::array<bool, kNumLegs>& legs) const {
  std::array<Eigen::Vector3d, kNumLegs> feet;
  for (int leg = 0; leg < kNumLegs; ++leg) feet[leg] = landing_foot(leg);
  return stance_targets(balance_, view, target, legs, feet, policy_.locomotion.stance_kd, config_.flight_kp,
                        config_.flight_kd);
}

JointTargets RunningJump::run(const PolicyTick& tick) {
  const RobotView& view = tick.view;
  now_ = tick.time_in_state;
  track_heading(tick);
  const double t = now_ - phase_start_;
  clear_jump_signal_when_due(view.height, now_);
  BodyTarget target;
  target.velocity = run_velocity_;
  switch (phase_) {
    case Phase::Crouch: {
      if (t >= config_.crouch_time) begin(Phase::Push, now_);
      target.height = config_.crouch_height;
      return stance(view, target, push_legs_);
    }
    case Phase::Push: {
      // Take-off speed that carries the CoM from ĥ to the target apex: √(2 g (h* − ĥ)).
      double needed = std::sqrt(2 * kGravityAcceleration * std::max(0.0, target_height_ - view.height));
      double extension = 0;
      for (int leg = 0; leg < kNumLegs; ++leg)
        if (push_legs_[leg]) extension = std::max(extension, (view.foot[leg] - hip_position(leg)).norm());
      if (view.vertical_velocity >= needed || extension >= config_.leg_extension_limit || t >= config_.push_timeout) {
        // Ballistic flight from the estimates: up at v̂z, down to walking height.
        double vz = std::max(0.0, view.vertical_velocity), drop = std::max(0.0, view.height - policy_.stand.h_walk);
        predicted_flight_ = (vz + std::sqrt(vz * vz + 2 * kGravityAcceleration * drop)) / kGravityAcceleration;
        begin(Phase::Flight, now_);
      }
      target.vertical_accel =
          std::clamp(config_.push_velocity_gain * (needed - view.vertical_velocity), 0.0, config_.push_accel_max);
      return stance(view, target, push_legs_);
    }
    case Phase::Flight: {
      // Touchdown, from o: two feet pushed off the pose they hold, or (the estimate) the CoM back
      // at walking height while falling.
      int compressed = 0;
      JointTargets out;
      // The feet sweep backwards at the running speed to reach the landing pose at the predicted
      // touchdown, so they meet the ground at rest.
      // The sweep takes the last sweep_time of the flight; before it the feet wait ahead.
      const double remaining = std::max(0.0, predicted_flight_ - t), sweep_time = 0.06;
      const Eigen::Vector3d sweep =
          remaining > 0 ? Eigen::Vector3d(-run_velocity_.x(), -run_velocity_.y(), 0) : Eigen::Vector3d::Zero();
      for (int leg = 0; leg < kNumLegs; ++leg) {
        Eigen::Vector3d foot = landing_foot(leg);
        foot.head<2>() -= sweep.head<2>() * std::min(remaining, sweep_time);
        // Tucked on the way up (clear of the ground at speed), extended for the landing.
        double extend = std::clamp(1.0 - (remaining - 0.1) / 0.1, 0.0, 1.0);
        foot.z() = -(config_.tuck_foot_height + extend * (config_.landing_foot_height - config_.tuck_foot_height));
        Eigen::Vector3d q = leg_inverse_kinematics(leg, foot);
        Eigen::Vector3d qd = Eigen::Vector3d::Zero();
        if (remaining <= sweep_time) qd = foot_jacobian(leg, view.q[leg]).fullPivLu().solve(sweep);
        // A leg shortened, or a foot pushed up, against the pose it holds has met the ground.
        Eigen::Vector3d hip = hip_position(leg);
        bool shorter = (view.foot[leg] - hip).norm() < (foot - hip).norm() - config_.touchdown_compression;
        bool raised = view.foot[leg].z() > foot.z() + config_.touchdown_compression;
        // Only once the legs have had 30 ms to reach the landing pose: before, they lag it.
        if (remaining < 0.1 - 0.03 && (shorter || raised)) ++compressed;
        set_leg_pd(out, leg, q, qd, config_.flight_kp, config_.flight_kd);
      }
      bool falling = view.vertical_velocity < 0;
      bool low = view.height <= policy_.stand.h_walk;
      if (t >= config_.max_flight_time || (t > 0.05 && falling && (compressed >= 2 || low))) {
        jump_signal_ = false;
        begin(Phase::Land, now_);
      }
      return out;
    }
    case Phase::Land: {
      if (t >= config_.landing_time) begin(Phase::Done, now_);
      target.height = policy_.stand.h_walk;
      return stance(view, target, {true, true, true, true});
    }
    case Phase::Done:
      break;
  }
  target.height = policy_.stand.h_walk;
  return stance(view, target, {true, true, true, true});
}

std::optional<StateId> RunningJump::next(const PolicyTick&) const {
  if (phase_ == Phase::Done) return StateId::Locomotion;
  return std::nullopt;
}

std::array<double, kNumLegs> RunningJump::stance_phase() const {
  double p = phase_ == Phase::Flight ? -1.0 : 0.5;
  return {p, p, p, p};
}

}  // namespace set
