// The analytic leg model (estimator/kinematics.h) against MuJoCo's forward kinematics of
// assets/cyberdog2.xml: the one check that its geometry is the robot's.
#include <gtest/gtest.h>

#include "common/paths.h"
#include "common/random.h"
#include "engine/robot/sensors.h"
#include "estimator/kinematics.h"

namespace set {

TEST(LegKinematics, ForwardKinematicsMatchesMujoco) {
  auto m = load_model(project_root() / "assets/scene.xml");
  RobotIndex ix = index_robot(m.get());
  SensorConfig off;
  off.enabled = false;
  SensorModel sensors(m.get(), ix, off);
  Rng rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    std::array<double, kNumJoints> q{};
    for (int leg = 0; leg < kNumLegs; ++leg) {  // within the model's joint limits
      q[3 * leg] = rng.uniform(-0.6, 0.6);
      q[3 * leg + 1] = rng.uniform(-0.9, 2.7);
      q[3 * leg + 2] = rng.uniform(-2.5, -0.55);
    }
    double feet[12];
    sensors.feet_from_joints(q.data(), feet);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      Eigen::Vector3d p = foot_position(leg, {q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]});
      Eigen::Vector3d kf = leg_kinematics(leg, {q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]}).foot;  // the KF's form
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(p[i], feet[3 * leg + i], 1e-9) << "leg " << leg << " axis " << i;
        EXPECT_NEAR(kf[i], feet[3 * leg + i], 1e-9) << "leg " << leg << " axis " << i;
      }
    }
  }
}

}  // namespace set
