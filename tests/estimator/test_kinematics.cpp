// The leg model's own consistency (estimator/kinematics.h): the zero pose, mirror symmetry, the
// Jacobian against finite differences and the inverse against the forward kinematics. Its match
// with MuJoCo's model is tests/robot/leg_kinematics_test.cpp.
#include <gtest/gtest.h>

#include "common/random.h"
#include "estimator/kinematics.h"

namespace set {

namespace {
using Vec3 = Eigen::Vector3d;

// Poses with the foot below the abad axis: the branch the inverse returns (the walking workspace).
Vec3 random_pose(Rng& rng) {
  Vec3 q(rng.uniform(-0.6, 0.6), 0, 0);
  do {
    q[1] = rng.uniform(-0.5, 1.4);
    q[2] = rng.uniform(-2.4, -0.6);
  } while (foot_position(1, {0.0, q[1], q[2]})[2] > -0.08);
  return q;
}
}  // namespace

TEST(LegKinematics, ZeroPoseAndMirrorSymmetry) {
  // abad 0, hip 0, knee 0: the foot hangs straight below the hip joint.
  const Vec3 fr = foot_position(0, {0, 0, 0});
  EXPECT_NEAR(fr.x(), 0.164 + 0.0055, 1e-12);
  EXPECT_NEAR(fr.y(), -0.042 - 0.094, 1e-12);
  EXPECT_NEAR(fr.z(), -0.12 - 0.17391, 1e-12);
  // Standing (hip > 0, knee < 0): the foot is below and near the hip in x.
  const Vec3 stand = foot_position(1, {0, 0.8, -1.6});
  EXPECT_LT(stand.z(), -0.2);
  EXPECT_NEAR(stand.x(), 0.164, 0.06);
  EXPECT_GT(stand.y(), 0.1);  // FL is on the left
  // RL mirrors RR in y for the same hip and knee when the abad angle flips sign.
  const Vec3 rr = foot_position(2, {0.1, 0.8, -1.6}), rl = foot_position(3, {-0.1, 0.8, -1.6});
  EXPECT_NEAR(rr.y(), -rl.y(), 1e-12);
  EXPECT_NEAR(rr.z(), rl.z(), 1e-12);
}

TEST(LegKinematics, JacobianMatchesFiniteDifferences) {
  Rng rng(2);
  for (int trial = 0; trial < 20; ++trial)
    for (int leg = 0; leg < 4; ++leg) {
      const Vec3 q = random_pose(rng);
      const Eigen::Matrix3d J = foot_jacobian(leg, q);
      EXPECT_LT((leg_kinematics(leg, {q[0], q[1], q[2]}).jacobian - J).norm(), 1e-12);  // the KF's form
      for (int j = 0; j < 3; ++j) {
        Vec3 e = Vec3::Zero();
        e[j] = 1e-6;
        const Vec3 fd = (foot_position(leg, q + e) - foot_position(leg, q - e)) / 2e-6;
        EXPECT_LT((fd - J.col(j)).norm(), 1e-7) << "leg " << leg << " joint " << j;
      }
    }
}

TEST(LegKinematics, InverseKinematicsRoundTripsWithKneeBackwards) {
  Rng rng(3);
  for (int trial = 0; trial < 200; ++trial)
    for (int leg = 0; leg < 4; ++leg) {
      const Vec3 q = random_pose(rng);
      const Vec3 target = foot_position(leg, q);
      const Vec3 solved = leg_inverse_kinematics(leg, target);
      EXPECT_LT((foot_position(leg, solved) - target).norm(), 1e-9);
      EXPECT_LT(solved[2], 0.0);
      EXPECT_NEAR(solved[0], q[0], 1e-9);
    }
}

}  // namespace set
