#include "engine/policy/locomotion.h"

#include <algorithm>
#include <cmath>

#include "common/gravity.h"
#include "estimator/kinematics.h"

namespace set {

namespace {
double approach(double value, double goal, double step) { return value + std::clamp(goal - value, -step, step); }
}  // namespace

Locomotion::Locomotion(const PolicyConfig& config) : config_(config), balance_(config.locomotion, config.mass) {
  for (int leg = 0; leg < kNumLegs; ++leg) {
    Eigen::Vector3d stand = foot_position(leg, {config.stand_pose[0], config.stand_pose[1], config.stand_pose[2]});
    nominal_[leg] = {hip_position(leg).x(), stand.y(), stand.z()};
  }
}

void Locomotion::enter(const RobotView& view) {
  gait_.reset(config_.locomotion.duty_walk);
  // Start from the estimated velocity: standing that is zero, after a skill the running speed.
  smoothed_ = Command{};
  smoothed_.vx = view.velocity.x();
  smoothed_.vy = view.velocity.y();
  touched_down_ = false;
  heading_correction_ = 0;
  velocity_integral_.setZero();
  yaw_integral_ = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    was_stance_[leg] = true;
    liftoff_[leg] = view.foot[leg];
    travelled_[leg].setZero();
  }
}

void Locomotion::ramp_command(const Command& goal, double dt) {
  const auto& a = config_.locomotion.command_accel;
  smoothed_.vx = approach(smoothed_.vx, goal.vx, a[0] * dt);
  smoothed_.vy = approach(smoothed_.vy, goal.vy, a[1] * dt);
  smoothed_.yaw_rate = approach(smoothed_.yaw_rate, goal.yaw_rate, a[2] * dt);
  smoothed_.jump_height = goal.jump_height;
}

double Locomotion::ground_z(const RobotView& view, const Eigen::Vector3d& xy, double lift) const {
  // The foot-sphere centre on flat ground lies on up·p = −(ĥ − trunk CoM offset) + radius.
  const Eigen::Vector3d up = -view.gravity;
  double plane = -(view.height - TrunkGeometry::kComZ) + LegGeometry::kFootRadius + lift;
  return (plane - up.x() * xy.x() - up.y() * xy.y()) / std::max(up.z(), 0.3);
}

Eigen::Vector3d Locomotion::foothold(int leg, const RobotView& view) const {
  const auto& c = config_.locomotion;
  const double stance_time = gait_.duty() * c.gait_period;
  const Eigen::Vector3d& v = view.velocity;
  const double yaw = smoothed_.yaw_rate;
  const Eigen::Vector3d& nom = nominal_[leg];
  Eigen::Vector2d shift(v.x() * stance_time / 2 + c.raibert_gain * (v.x() - smoothed_.vx),
                        v.y() * stance_time / 2 + c.raibert_gain * (v.y() - smoothed_.vy));
  shift += Eigen::Vector2d(-nom.y(), nom.x()) * yaw * stance_time / 2;                 // turning
  shift += 0.5 * (view.height / kGravityAcceleration) * Eigen::Vector2d(v.y() * yaw, -v.x() * yaw);  // centrifugal
  shift = shift.cwiseMax(-c.foothold_clamp).cwiseMin(c.foothold_clamp);
  return {nom.x() + shift.x(), nom.y() + shift.y(), 0};
}

JointTargets Locomotion::run(const PolicyTick& tick) {
  const auto& c = config_.locomotion;
  const RobotView& view = tick.view;
  ramp_command(tick.command, tick.dt);
  double speed = std::hypot(smoothed_.vx, smoothed_.vy);
  gait_.advance(tick.dt, c.gait_period, speed >= c.run_speed ? c.duty_run : c.duty_walk);

  std::array<bool, kNumLegs> stance{};
  for (int leg = 0; leg < kNumLegs; ++leg) stance[leg] = gait_.in_stance(leg);

  BodyTarget target;
  target.velocity = {smoothed_.vx, smoothed_.vy, 0};
  for (int i = 0; i < 2; ++i) {
    double error = target.velocity[i] - view.velocity[i];
    velocity_integral_[i] = std::clamp(velocity_integral_[i] + c.velocity_integral_gain * error * tick.dt,
                                       -c.accel_limit, c.accel_limit);
  }
  target.accel_bias = velocity_integral_;
  // A pending heading correction adds a bounded yaw rate until the angle is turned.
  double correction_rate = std::clamp(3.0 * heading_correction_, -1.5, 1.5);
  heading_correction_ -= correction_rate * tick.dt;
  target.yaw_rate = smoothed_.yaw_rate + correction_rate;
  yaw_integral_ = std::clamp(yaw_integral_ + c.yaw_integral_gain * (target.yaw_rate - view.omega.z()) * tick.dt,
                             -c.yaw_accel_limit, c.yaw_accel_limit);
  target.yaw_accel_bias = yaw_integral_;
  target.height = config_.stand.h_walk;
  auto forces = balance_.foot_forces(view, target, stance);
  auto tau = BalanceController::joint_torques(view, forces);

  JointTargets out;
  touched_down_ = false;
  const double swing_time = (1 - gait_.duty()) * c.gait_period;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    Eigen::Vector3d q_target = view.q[leg], qd_target;
    std::array<double, 3> kp{0, 0, 0}, kd = c.stance_kd;
    const Eigen::Matrix3d J = foot_jacobian(leg, view.q[leg]);
    if (stance[leg]) {
      // A planted foot moves against the body: ṗ = −v − ω × p.
      Eigen::Vector3d foot_rate = -view.velocity - view.omega.cross(view.foot[leg]);
      qd_target = J.fullPivLu().solve(foot_rate);
      for (int j = 0; j < 3; ++j) out.tau_ff[3 * leg + j] = tau[3 * leg + j];
    } else {
      if (was_stance_[leg]) {
        liftoff_[leg] = view.foot[leg];
        travelled_[leg].setZero();
      }
      travelled_[leg] += view.velocity * tick.dt;
      const double s = std::clamp(gait_.swing_progress(leg), 0.0, 1.0);
      const double remaining = (1 - s) * swing_time;
      Eigen::Vector3d start = liftoff_[leg] - travelled_[leg];
      Eigen::Vector3d goal = foothold(leg, view) + view.velocity * remaining;
      const double blend = s * s * (3 - 2 * s), blend_rate = 6 * s * (1 - s) / swing_time;
      Eigen::Vector3d p = start + (goal - start) * blend;
      const double lift = c.swing_height * 16 * s * s * (1 - s) * (1 - s) - c.touchdown_depth * s;
      p.z() = ground_z(view, p, lift);
      // Start and goal are fixed on the ground, so both move at −v in the body frame.
      Eigen::Vector3d rate = (goal - start) * blend_rate - view.velocity;
      rate.z() = c.swing_height * 32 * s * (1 - s) * (1 - 2 * s) / swing_time;
      q_target = leg_inverse_kinematics(leg, p);
      qd_target = J.fullPivLu().solve(rate);
      kp = c.swing_kp;
      kd = c.swing_kd;
    }
    touched_down_ |= stance[leg] && !was_stance_[leg];
    was_stance_[leg] = stance[leg];
    for (int j = 0; j < 3; ++j) {
      out.q[3 * leg + j] = q_target[j];
      out.qd[3 * leg + j] = qd_target[j];
      out.kp[3 * leg + j] = kp[j];
      out.kd[3 * leg + j] = kd[j];
    }
  }
  return out;
}

std::array<double, kNumLegs> Locomotion::stance_phase() const {
  std::array<double, kNumLegs> phase{};
  for (int leg = 0; leg < kNumLegs; ++leg) phase[leg] = gait_.in_stance(leg) ? gait_.stance_progress(leg) : -1.0;
  return phase;
}

}  // namespace set
