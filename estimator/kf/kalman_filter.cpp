#include "estimator/kf/kalman_filter.h"

#include <algorithm>

#include "common/gravity.h"
#include "estimator/kinematics.h"

namespace set {

namespace {
using Vec3 = Eigen::Vector3d;

Eigen::Matrix3d exp_so3(const Vec3& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

Eigen::Matrix3d orthonormalized(const Eigen::Matrix3d& R) { return Eigen::Quaterniond(R).normalized().toRotationMatrix(); }

std::array<double, 3> leg_q(const Observation& o, int leg) { return {o.q(3 * leg), o.q(3 * leg + 1), o.q(3 * leg + 2)}; }
}  // namespace

KalmanFilterEstimator::KalmanFilterEstimator(const KfConfig& config, std::string name)
    : config_(config), name_(std::move(name)) {}

double KalmanFilterEstimator::stance_trust(double phase, double window) {
  if (phase < 0) return 0.0;  // swing
  phase = std::min(phase, 1.0);
  if (phase < window) return phase / window;
  if (phase > 1.0 - window) return (1.0 - phase) / window;
  return 1.0;
}

void KalmanFilterEstimator::initialize(const Observation& o) {
  Vec3 g(o.gravity(0), o.gravity(1), o.gravity(2));
  if (g.norm() < 1e-6) g = Vec3(0, 0, -1);
  R_ = Eigen::Quaterniond::FromTwoVectors(g.normalized(), Vec3(0, 0, -1)).toRotationMatrix();
  double height = 0;
  std::array<Vec3, 4> feet;
  for (int i = 0; i < 4; ++i) {
    feet[i] = R_ * leg_kinematics(i, leg_q(o, i)).foot;
    height += (LegGeometry::kFootRadius - feet[i].z()) / 4;  // as if every foot stood on the ground
  }
  x_.setZero();
  x_(2) = height;
  for (int i = 0; i < 4; ++i) x_.segment<3>(6 + 3 * i) = x_.head<3>() + feet[i];
  P_ = Eigen::Matrix<double, 18, 18>::Identity() * config_.initial_covariance;
  initialized_ = true;
}

void KalmanFilterEstimator::predict(const Vec3& gyro, const Vec3& accel, double dt) {
  R_ = R_ * exp_so3(gyro * dt);
  const Vec3 a = R_ * accel + Vec3(0, 0, -kGravityAcceleration);
  x_.head<3>() += x_.segment<3>(3) * dt + 0.5 * a * dt * dt;
  x_.segment<3>(3) += a * dt;
  Eigen::Matrix<double, 18, 18> F = Eigen::Matrix<double, 18, 18>::Identity();
  F.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity() * dt;
  P_ = F * P_ * F.transpose();
  for (int k = 0; k < 3; ++k) {
    P_(k, k) += dt / 20.0 * config_.imu_process_noise_position;
    P_(3 + k, 3 + k) += dt * kGravityAcceleration / 20.0 * config_.imu_process_noise_velocity;
  }
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k)
      P_(6 + 3 * i + k, 6 + 3 * i + k) +=
          dt * config_.foot_process_noise_position * (1.0 + (1.0 - trust_[i]) * config_.untrusted_scale);
}

Privileged KalmanFilterEstimator::update(const Observation& o, const ImuExtension& imu) {
  for (int i = 0; i < 4; ++i) trust_[i] = stance_trust(imu.stance_phase[i], config_.trust_window);
  if (!initialized_) initialize(o);

  Vec3 omega(o.omega(0), o.omega(1), o.omega(2));
  if (imu.count > 0) {
    omega.setZero();
    for (int s = 0; s < std::min(imu.count, kMaxImuSamples); ++s) {
      const Vec3 gyro(imu.gyro[s][0], imu.gyro[s][1], imu.gyro[s][2]);
      predict(gyro, Vec3(imu.accel[s][0], imu.accel[s][1], imu.accel[s][2]), imu.dt);
      omega += gyro;
    }
    omega /= std::min(imu.count, kMaxImuSamples);
  }
  // Roll and pitch toward the measured projected gravity: R <- R Exp(k g_meas x g_pred).
  Vec3 g_meas(o.gravity(0), o.gravity(1), o.gravity(2));
  if (g_meas.norm() > 1e-6) {
    const Vec3 g_pred = R_.transpose() * Vec3(0, 0, -1);
    R_ = orthonormalized(R_ * exp_so3(config_.gravity_correction_gain * g_meas.normalized().cross(g_pred)));
  }

  // Leg-kinematics measurement, 28 rows: 12 relative positions, 12 velocities, 4 heights.
  Eigen::Matrix<double, 28, 18> H = Eigen::Matrix<double, 28, 18>::Zero();
  Eigen::Matrix<double, 28, 1> y, noise;
  for (int i = 0; i < 4; ++i) {
    const LegKinematics leg = leg_kinematics(i, leg_q(o, i));
    const Vec3 qd(o.qd(3 * i), o.qd(3 * i + 1), o.qd(3 * i + 2));
    const double trust = trust_[i], inflate = 1.0 + (1.0 - trust) * config_.untrusted_scale;
    H.block<3, 3>(3 * i, 0) = -Eigen::Matrix3d::Identity();
    H.block<3, 3>(3 * i, 6 + 3 * i) = Eigen::Matrix3d::Identity();
    y.segment<3>(3 * i) = R_ * leg.foot;
    H.block<3, 3>(12 + 3 * i, 3) = Eigen::Matrix3d::Identity();
    const Vec3 v_leg = -R_ * (omega.cross(leg.foot) + leg.jacobian * qd);
    y.segment<3>(12 + 3 * i) = trust * v_leg + (1.0 - trust) * x_.segment<3>(3);
    H(24 + i, 6 + 3 * i + 2) = 1.0;
    y(24 + i) = trust * LegGeometry::kFootRadius + (1.0 - trust) * x_(6 + 3 * i + 2);
    noise.segment<3>(3 * i).setConstant(config_.foot_sensor_noise_position);
    noise.segment<3>(12 + 3 * i).setConstant(config_.foot_sensor_noise_velocity * inflate);
    noise(24 + i) = config_.foot_height_sensor_noise * inflate;
  }
  const Eigen::Matrix<double, 18, 28> PHt = P_ * H.transpose();
  Eigen::Matrix<double, 28, 28> S = H * PHt;
  S.diagonal() += noise;
  const Eigen::LDLT<Eigen::Matrix<double, 28, 28>> solver(S);
  x_ += PHt * solver.solve(y - H * x_);
  P_ -= PHt * solver.solve(PHt.transpose());
  P_ = 0.5 * (P_ + P_.transpose()).eval();

  const Vec3 v_body = R_.transpose() * x_.segment<3>(3) + omega.cross(kTrunkCom);
  Privileged out;
  out.h = x_(2) + (R_ * kTrunkCom).z();
  out.vx = v_body.x();
  out.vy = v_body.y();
  out.vz = v_body.z();
  return out;
}

}  // namespace set
