// The skills' heading meter (engine/policy/heading_meter.h): the turn about the world vertical
// from body-frame gyro readings alone, through a flip's full turn as well as on the ground.
#include "engine/policy/heading_meter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace set {

namespace {

// The body's attitude R(s) = Rz(yaw s) R0 Ry(pitch s) Rx(roll s) for s from 0 to 1, fed to the
// meter as body-frame rates ω = Rᵀ Ṙ (finite differences of the exact attitude, n ticks).
double meter_turn(double yaw, double pitch, double roll, const Eigen::Matrix3d& start = Eigen::Matrix3d::Identity(),
                  int n = 500) {
  auto attitude = [&](double s) {
    return Eigen::Matrix3d(Eigen::AngleAxisd(yaw * s, Eigen::Vector3d::UnitZ()) * start *
                           Eigen::AngleAxisd(pitch * s, Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(roll * s, Eigen::Vector3d::UnitX()));
  };
  const double dt = 1.0 / n;
  HeadingMeter meter;
  meter.reset(attitude(0).transpose() * Eigen::Vector3d(0, 0, -1));  // gravity in the body frame
  for (int i = 0; i < n; ++i) {
    const Eigen::AngleAxisd step(attitude(i * dt).transpose() * attitude((i + 1) * dt));
    meter.update(step.axis() * step.angle() / dt, dt);
  }
  return meter.change();
}

constexpr double kDeg = M_PI / 180;

}  // namespace

TEST(HeadingMeter, ATurnOnTheGroundIsItsYawAngle) {
  EXPECT_NEAR(meter_turn(30 * kDeg, 0, 0), 30 * kDeg, 1e-9);
  EXPECT_NEAR(meter_turn(-100 * kDeg, 0, 0), -100 * kDeg, 1e-9);
}

TEST(HeadingMeter, AFullBackflipOrSideflipLeavesOnlyTheTurnAboutTheVertical) {
  // 360° of pitch (or roll) with 12° of yaw on the way: the heading changed by the 12° alone.
  EXPECT_NEAR(meter_turn(12 * kDeg, -2 * M_PI, 0), 12 * kDeg, 1e-6);
  EXPECT_NEAR(meter_turn(-8 * kDeg, 0, 2 * M_PI), -8 * kDeg, 1e-6);
  // A flip with some roll mixed in lands turned by the yaw, whatever the path.
  EXPECT_NEAR(meter_turn(5 * kDeg, -2 * M_PI, 0.3), 5 * kDeg, 1e-6);
}

TEST(HeadingMeter, MeasuresAboutTheVerticalWhenTheTrunkStartsTilted) {
  const Eigen::Matrix3d tilted(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(-0.15, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(meter_turn(25 * kDeg, 0, 0, tilted), 25 * kDeg, 1e-6);
}

TEST(HeadingMeter, StartsAtZeroAndIgnoresAStillGyro) {
  HeadingMeter meter;
  meter.reset({0, 0, -1});
  EXPECT_EQ(meter.change(), 0);
  meter.update(Eigen::Vector3d::Zero(), 0.002);
  EXPECT_EQ(meter.change(), 0);
}

}  // namespace set
