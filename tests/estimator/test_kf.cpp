// The Kalman-filter baseline on a synthetic trotting trunk whose stance feet stay fixed on flat
// ground and whose IMU is consistent.
#include <gtest/gtest.h>

#include <cmath>

#include "common/gravity.h"
#include "common/random.h"
#include "estimator/kf/kalman_filter.h"
#include "estimator/kinematics.h"

using namespace set;
using Vec3 = Eigen::Vector3d;

TEST(KalmanFilter, StanceTrustRampsAndSwingIsUntrusted) {
  EXPECT_DOUBLE_EQ(KalmanFilterEstimator::stance_trust(-1, 0.2), 0.0);
  EXPECT_DOUBLE_EQ(KalmanFilterEstimator::stance_trust(0.0, 0.2), 0.0);
  EXPECT_DOUBLE_EQ(KalmanFilterEstimator::stance_trust(0.1, 0.2), 0.5);
  EXPECT_DOUBLE_EQ(KalmanFilterEstimator::stance_trust(0.5, 0.2), 1.0);
  EXPECT_DOUBLE_EQ(KalmanFilterEstimator::stance_trust(0.9, 0.2), 0.5);
}

TEST(KalmanFilter, ConvergesToTrueHeightAndVelocityOfATrottingTrunk) {
  // Truth: the trunk origin moves at constant world velocity with constant, tilted orientation.
  const Vec3 v_world(0.5, 0.1, 0.0);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3, Vec3::UnitZ()) * Eigen::AngleAxisd(-0.03, Vec3::UnitY()) *
                             Eigen::AngleAxisd(0.05, Vec3::UnitX())).toRotationMatrix();
  const Vec3 p0(0, 0, 0.24);
  std::array<Vec3, 4> nominal;  // foot offsets in the body frame at the stand pose
  for (int i = 0; i < 4; ++i) nominal[i] = leg_kinematics(i, {0, 0.8, -1.6}).foot;
  const double period = 0.5, duty = 0.7, rate = 50, physics_dt = 0.001;
  const std::array<double, 4> offset = {0.0, 0.5, 0.5, 0.0};  // trot: diagonal pairs
  auto phase_of = [&](int leg, double t) { return std::fmod(t / period + offset[leg] + 1.0, 1.0); };
  // Where a foot stands during the stance that began at time t_td: below its nominal spot then.
  auto foot_world = [&](int leg, double t) -> Vec3 {
    const double ph = phase_of(leg, t);
    const double t_td = t - ph * period;  // touchdown of this cycle
    auto stand_at = [&](double when) {
      Vec3 f = p0 + v_world * when + R * nominal[leg];
      f.z() = LegGeometry::kFootRadius;
      return f;
    };
    if (ph < duty) return stand_at(t_td + 0.5 * duty * period);
    const double s = (ph - duty) / (1 - duty);  // swing: move to the next stance spot, lifted
    Vec3 f = (1 - s) * stand_at(t_td + 0.5 * duty * period) + s * stand_at(t_td + period + 0.5 * duty * period);
    f.z() += 0.06 * std::sin(3.14159265358979 * s);
    return f;
  };
  auto observe = [&](double t, Observation& o, ImuExtension& imu, Rng& rng) {
    const Vec3 p = p0 + v_world * t;
    const Vec3 g = R.transpose() * Vec3(0, 0, -1);
    for (int k = 0; k < 3; ++k) o.values[Observation::kGravity + k] = g[k] + rng.symmetric(0.02);
    for (int k = 0; k < 3; ++k) o.values[Observation::kOmega + k] = rng.symmetric(0.05);
    for (int leg = 0; leg < 4; ++leg) {
      const Vec3 rel = R.transpose() * (foot_world(leg, t) - p);
      const Vec3 rel_next = R.transpose() * (foot_world(leg, t + 1e-5) - (p + v_world * 1e-5));
      const Vec3 q = leg_inverse_kinematics(leg, rel);
      const Vec3 qd = foot_jacobian(leg, q).partialPivLu().solve((rel_next - rel) / 1e-5);
      for (int j = 0; j < 3; ++j) {
        o.values[Observation::kQ + 3 * leg + j] = q[j] + rng.symmetric(0.002);
        o.values[Observation::kQd + 3 * leg + j] = qd[j] + rng.symmetric(0.1);
      }
      const double ph = phase_of(leg, t);
      imu.stance_phase[leg] = ph < duty ? ph / duty : -1.0;
    }
    imu.count = static_cast<int>(1.0 / rate / physics_dt);
    imu.dt = physics_dt;
    const Vec3 specific_force = R.transpose() * Vec3(0, 0, kGravityAcceleration);  // no acceleration: gravity only
    for (int s = 0; s < imu.count; ++s)
      for (int k = 0; k < 3; ++k) {
        imu.gyro[s][k] = rng.symmetric(0.05);
        imu.accel[s][k] = specific_force[k] + rng.symmetric(0.3);
      }
  };

  KalmanFilterEstimator kf;
  Rng rng(5);
  Observation o;
  ImuExtension imu;
  const Vec3 v_true = R.transpose() * v_world;
  const double h_true = p0.z() + (R * kTrunkCom).z();
  double err_h = 0, err_v = 0;
  int n = 0;
  for (int tick = 1; tick <= 150; ++tick) {
    const double t = tick / rate;
    observe(t, o, imu, rng);
    Privileged est = kf.update(o, imu);
    if (tick > 100) {
      err_h = std::max(err_h, std::abs(est.h - h_true));
      err_v = std::max(err_v, (Vec3(est.vx, est.vy, est.vz) - v_true).norm());
      ++n;
    }
  }
  RecordProperty("max_height_error_m", std::to_string(err_h));
  RecordProperty("max_velocity_error_mps", std::to_string(err_v));
  EXPECT_LT(err_h, 0.005) << "height error, m";
  EXPECT_LT(err_v, 0.05) << "velocity error, m/s";
  // Roll and pitch follow the truth (yaw is free).
  const Vec3 g_est = kf.orientation().transpose() * Vec3(0, 0, -1), g_true = R.transpose() * Vec3(0, 0, -1);
  EXPECT_LT((g_est - g_true).norm(), 0.02);
  EXPECT_EQ(n, 50);
}
