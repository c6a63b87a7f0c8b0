#include <gtest/gtest.h>

#include "engine/robot/actuator.h"

namespace set {

TEST(Actuator, ClampsToTheTorqueLimitBothWays) {
  RobotConfig r;
  EXPECT_DOUBLE_EQ(limit_torque(30, 0, r), 12.0);
  EXPECT_DOUBLE_EQ(limit_torque(-30, 0, r), -12.0);
  EXPECT_DOUBLE_EQ(limit_torque(5, 0, r), 5.0);
}

TEST(Actuator, MotoringTorqueFollowsTheTorqueSpeedCurve) {
  RobotConfig r;
  EXPECT_DOUBLE_EQ(limit_torque(20, 11.52, r), 12.0);          // knee of the curve: full torque
  EXPECT_NEAR(limit_torque(20, (11.52 + 30.997) / 2, r), 6.0, 1e-9);  // half-way: half torque
  EXPECT_NEAR(limit_torque(-20, -(11.52 + 30.997) / 2, r), -6.0, 1e-9);
  EXPECT_DOUBLE_EQ(limit_torque(20, 30.997, r), 0.0);          // no-load speed: nothing
  EXPECT_DOUBLE_EQ(limit_torque(20, 40.0, r), 0.0);
  EXPECT_NEAR(limit_torque(3, 25.0, r), 3.0, 1e-12);           // under the curve: unchanged
}

TEST(Actuator, BrakingTorqueIsLimitedByTheClampOnly) {
  RobotConfig r;
  EXPECT_DOUBLE_EQ(limit_torque(-20, 25.0, r), -12.0);
  EXPECT_DOUBLE_EQ(limit_torque(20, -40.0, r), 12.0);
}

TEST(Actuator, PdLawWithStrengthAndGainScales) {
  RobotConfig r;
  JointTargets t;
  t.q.fill(1.0);
  t.qd.fill(0.5);
  t.tau_ff.fill(0.25);
  t.kp.fill(2.0);
  t.kd.fill(0.1);
  double q[kNumJoints], qd[kNumJoints], tau[kNumJoints];
  for (int k = 0; k < kNumJoints; ++k) q[k] = 0.5, qd[k] = 0.0;
  compute_torques(t, q, qd, r, 1.0, 1.0, 1.0, tau);
  EXPECT_NEAR(tau[0], 2.0 * 0.5 + 0.1 * 0.5 + 0.25, 1e-12);
  compute_torques(t, q, qd, r, 1.1, 0.9, 1.0, tau);
  EXPECT_NEAR(tau[5], 1.1 * (1.8 * 0.5 + 0.1 * 0.5 + 0.25), 1e-12);
  t.kp.fill(100.0);  // strength never lifts the torque past the limit
  compute_torques(t, q, qd, r, 1.1, 1.0, 1.0, tau);
  EXPECT_DOUBLE_EQ(tau[3], 12.0);
}

}  // namespace set
