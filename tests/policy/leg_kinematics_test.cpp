#include <gtest/gtest.h>

#include "common/paths.h"
#include "common/random.h"
#include "engine/policy/leg_kinematics.h"
#include "engine/robot/sensors.h"

namespace set {

namespace {
// Poses with the foot below the abad axis: the branch the IK returns (the walking workspace).
std::array<double, kNumJoints> random_pose(Rng& rng) {
  std::array<double, kNumJoints> q{};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    q[3 * leg] = rng.uniform(-0.6, 0.6);
    do {
      q[3 * leg + 1] = rng.uniform(-0.5, 1.4);
      q[3 * leg + 2] = rng.uniform(-2.4, -0.6);
    } while (foot_position(1, {0.0, q[3 * leg + 1], q[3 * leg + 2]})[2] > -0.08);
  }
  return q;
}
}  // namespace

TEST(LegKinematics, ForwardKinematicsMatchesMujoco) {
  auto m = load_model(project_root() / "assets/scene.xml");
  RobotIndex ix = index_robot(m.get());
  SensorConfig off;
  off.enabled = false;
  SensorModel sensors(m.get(), ix, off);
  Rng rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    auto q = random_pose(rng);
    double feet[12];
    sensors.feet_from_joints(q.data(), feet);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      Eigen::Vector3d p = foot_position(leg, {q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]});
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(p[i], feet[3 * leg + i], 1e-9) << "leg " << leg << " axis " << i;
    }
  }
}

TEST(LegKinematics, JacobianMatchesFiniteDifferences) {
  Rng rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    auto q = random_pose(rng);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      Eigen::Vector3d ql(q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]);
      Eigen::Matrix3d J = foot_jacobian(leg, ql);
      for (int j = 0; j < 3; ++j) {
        Eigen::Vector3d e = Eigen::Vector3d::Zero();
        e[j] = 1e-6;
        Eigen::Vector3d fd = (foot_position(leg, ql + e) - foot_position(leg, ql - e)) / 2e-6;
        EXPECT_LT((fd - J.col(j)).norm(), 1e-7);
      }
    }
  }
}

TEST(LegKinematics, InverseKinematicsRoundTripsWithKneeBackwards) {
  Rng rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    auto q = random_pose(rng);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      Eigen::Vector3d ql(q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]);
      Eigen::Vector3d target = foot_position(leg, ql);
      Eigen::Vector3d solved = leg_inverse_kinematics(leg, target);
      EXPECT_LT((foot_position(leg, solved) - target).norm(), 1e-9);
      EXPECT_LT(solved[2], 0.0);
      EXPECT_NEAR(solved[0], ql[0], 1e-9);
    }
  }
}

}  // namespace set
