#include "engine/policy/balance_controller.h"

#include <algorithm>

#include "common/gravity.h"
#include "estimator/kinematics.h"

namespace set {

namespace {
// The trunk's centre of mass as the controller models it: on the sagittal plane (y = 0), so the
// model stays left-right symmetric; trunk frame, m.
const Eigen::Vector3d kSagittalTrunkCom(TrunkGeometry::kComX, 0.0, TrunkGeometry::kComZ);

Eigen::Matrix3d skew(const Eigen::Vector3d& r) {
  Eigen::Matrix3d s;
  s << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return s;
}
}  // namespace

std::array<Eigen::Vector3d, kNumLegs> BalanceController::foot_forces(const RobotView& view, const BodyTarget& target,
                                                                     const std::array<bool, kNumLegs>& stance) const {
  const auto& c = config_;
  // Desired body acceleration: horizontal velocity tracking, height servo along the vertical.
  const Eigen::Vector3d up = -view.gravity;
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  // Turning at constant body-frame velocity needs the centripetal acceleration ω × v.
  const Eigen::Vector2d centripetal(-target.yaw_rate * target.velocity.y(), target.yaw_rate * target.velocity.x());
  for (int i = 0; i < 2; ++i)
    accel[i] = std::clamp(c.velocity_gain * (target.velocity[i] - view.velocity[i]) + target.accel_bias[i] + centripetal[i],
                          -c.accel_limit, c.accel_limit);
  accel -= up * up.dot(accel);  // keep the horizontal part horizontal
  if (target.vertical_accel) {
    accel += up * std::max(*target.vertical_accel, -0.8 * kGravityAcceleration);  // a skill's push: its own limit
  } else {
    double vertical = c.height_kp * (target.height - view.height) - c.height_kd * view.vertical_velocity;
    accel += up * std::clamp(vertical, -0.8 * kGravityAcceleration, 2.0 * kGravityAcceleration);
  }
  const Eigen::Vector3d force = mass_ * (accel + kGravityAcceleration * up);
  Eigen::Vector3d alpha(c.attitude_kp[0] * (target.roll - view.roll) - c.attitude_kd[0] * view.omega.x(),
                        c.attitude_kp[1] * (target.pitch - view.pitch) - c.attitude_kd[1] * view.omega.y(),
                        c.attitude_kd[2] * (target.yaw_rate - view.omega.z()) + target.yaw_accel_bias);
  if (target.spin_axis == 0 || target.spin_axis == 1) {
    const int other = 1 - target.spin_axis;
    alpha[target.spin_axis] = target.spin_accel;
    alpha[other] = -c.attitude_kd[other] * view.omega[other];
  }
  const Eigen::Vector3d moment(c.body_inertia[0] * alpha.x(), c.body_inertia[1] * alpha.y(),
                               c.body_inertia[2] * alpha.z());

  std::array<Eigen::Vector3d, kNumLegs> out;
  for (auto& f : out) f.setZero();
  if (std::none_of(stance.begin(), stance.end(), [](bool s) { return s; })) return out;
  // Regularized weighted least squares: min |W (A f − w)|² + λ |f|², A = [I …; [r]× …]. Swing
  // legs have zero columns, so the regularization gives them zero force (fixed sizes, no heap).
  Eigen::Matrix<double, 6, 3 * kNumLegs> A = Eigen::Matrix<double, 6, 3 * kNumLegs>::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!stance[leg]) continue;
    A.block<3, 3>(0, 3 * leg).setIdentity();
    A.block<3, 3>(3, 3 * leg) = skew(view.foot[leg] - kSagittalTrunkCom);
  }
  Eigen::Matrix<double, 6, 1> w, weights;
  w << force, moment;
  weights << 1, 1, 1, c.torque_weight, c.torque_weight, c.torque_weight;
  const Eigen::Matrix<double, 6, 3 * kNumLegs> WA = weights.asDiagonal() * A;
  Eigen::Matrix<double, 3 * kNumLegs, 3 * kNumLegs> H = WA.transpose() * WA;
  H.diagonal().array() += c.force_regularization;
  const Eigen::Matrix<double, 3 * kNumLegs, 1> f = H.ldlt().solve(WA.transpose() * (weights.asDiagonal() * w));
  // Friction cone and unilateral contact along the vertical.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!stance[leg]) continue;
    Eigen::Vector3d fi = f.segment<3>(3 * leg);
    double normal = std::clamp(fi.dot(up), 0.0, c.max_normal_force);
    Eigen::Vector3d tangential = fi - up * fi.dot(up);
    double limit = c.friction * normal;
    if (tangential.norm() > limit) tangential *= limit / tangential.norm();
    out[leg] = up * normal + tangential;
  }
  return out;
}

std::array<double, kNumJoints> BalanceController::joint_torques(const RobotView& view,
                                                                const std::array<Eigen::Vector3d, kNumLegs>& forces) {
  std::array<double, kNumJoints> tau{};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    Eigen::Vector3d t = -foot_jacobian(leg, view.q[leg]).transpose() * forces[leg];
    for (int j = 0; j < 3; ++j) tau[3 * leg + j] = t[j];
  }
  return tau;
}

}  // namespace set
