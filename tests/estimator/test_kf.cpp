// Leg kinematics (Jacobian against finite differences) and the Kalman-filter baseline on a
// synthetic trotting trunk whose stance feet stay fixed on flat ground and whose IMU is consistent.
#include <gtest/gtest.h>

#include <cmath>

#include "common/random.h"
#include "estimator/kf/kalman_filter.h"
#include "estimator/kinematics.h"

using namespace set;
using Vec3 = Eigen::Vector3d;

TEST(LegKinematics, StandingPoseAndMirrorSymmetry) {
  // abad 0, hip 0, knee 0: the foot hangs straight below the hip joint.
  LegKinematics fr = leg_kinematics(0, {0, 0, 0});
  EXPECT_NEAR(fr.foot.x(), 0.164 + 0.0055, 1e-12);
  EXPECT_NEAR(fr.foot.y(), -0.042 - 0.094, 1e-12);
  EXPECT_NEAR(fr.foot.z(), -0.12 - 0.17391, 1e-12);
  // Standing (hip > 0, knee < 0): the foot is below and near the hip in x.
  LegKinematics stand = leg_kinematics(1, {0, 0.8, -1.6});
  EXPECT_LT(stand.foot.z(), -0.2);
  EXPECT_NEAR(stand.foot.x(), 0.164, 0.06);
  EXPECT_GT(stand.foot.y(), 0.1);  // FL is on the left
  // RL mirrors FR in x and y for the same joint angles but the abad sign flips the y motion.
  LegKinematics rr = leg_kinematics(2, {0.1, 0.8, -1.6}), rl = leg_kinematics(3, {-0.1, 0.8, -1.6});
  EXPECT_NEAR(rr.foot.y(), -rl.foot.y(), 1e-12);
  EXPECT_NEAR(rr.foot.z(), rl.foot.z(), 1e-12);
}

TEST(LegKinematics, JacobianMatchesFiniteDifferences) {
  Rng rng(3);
  for (int leg = 0; leg < 4; ++leg)
    for (int trial = 0; trial < 5; ++trial) {
      std::array<double, 3> q = {rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 1.5), rng.uniform(-2.5, -0.5)};
      LegKinematics k = leg_kinematics(leg, q);
      for (int j = 0; j < 3; ++j) {
        auto qp = q, qm = q;
        qp[j] += 1e-6;
        qm[j] -= 1e-6;
        Vec3 fd = (leg_kinematics(leg, qp).foot - leg_kinematics(leg, qm).foot) / 2e-6;
        EXPECT_LT((fd - k.jacobian.col(j)).norm(), 1e-8) << "leg " << leg << " joint " << j;
      }
    }
}

TEST(KalmanFilter, StanceTrustRampsAndSwingIsUntrusted) {
  EXPECT_DOUBLE_EQ(KalmanFilterEstimator::stance_trust(-1, 0.2), 0.0);
  EXPECT_DOUBLE_EQ(KalmanFilterEstimator::stance_trust(0.0, 0.2), 0.0);
  EXPECT_DOUBLE_EQ(KalmanFilterEstimator::stance_trust(0.1, 0.2), 0.5);
  EXPECT_DOUBLE_EQ(KalmanFilterEstimator::stance_trust(0.5, 0.2), 1.0);
  EXPECT_DOUBLE_EQ(KalmanFilterEstimator::stance_trust(0.9, 0.2), 0.5);
}

namespace {

// Joint angles that put the leg's foot at `target` (trunk frame), by Newton's method.
std::array<double, 3> inverse_kinematics(int leg, const Vec3& target) {
  std::array<double, 3> q = {0, 0.8, -1.6};
  for (int it = 0; it < 50; ++it) {
    LegKinematics k = leg_kinematics(leg, q);
    Vec3 dq = k.jacobian.partialPivLu().solve(target - k.foot);
    for (int j = 0; j < 3; ++j) q[j] += dq[j];
    if (dq.norm() < 1e-13) break;
  }
  return q;
}

}  // namespace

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
      f.z() = kFootRadius;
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
      const auto q = inverse_kinematics(leg, rel);
      const Vec3 qd = leg_kinematics(leg, q).jacobian.partialPivLu().solve((rel_next - rel) / 1e-5);
      for (int j = 0; j < 3; ++j) {
        o.values[Observation::kQ + 3 * leg + j] = q[j] + rng.symmetric(0.002);
        o.values[Observation::kQd + 3 * leg + j] = qd[j] + rng.symmetric(0.1);
      }
      const double ph = phase_of(leg, t);
      imu.stance_phase[leg] = ph < duty ? ph / duty : -1.0;
    }
    imu.count = static_cast<int>(1.0 / rate / physics_dt);
    imu.dt = physics_dt;
    const Vec3 specific_force = R.transpose() * Vec3(0, 0, 9.81);  // no acceleration: gravity only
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
