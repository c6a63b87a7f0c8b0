#pragma once
// The CyberDog2 model's rigid-body geometry, in the trunk frame, m (assets/cyberdog2.xml, the
// robot's link dimensions). The one copy: the leg kinematics, the Kalman filter and the policy
// read these; tests/robot/leg_kinematics_test.cpp holds them against MuJoCo's model.
#include <Eigen/Dense>

namespace set {

// One leg (FR, FL, RR, RL): the abad axis at (±kHipX, ±kHipY, 0) (front +x, left +y), about x;
// the hip joint kAbadToHip outward in y, about y; the knee kThigh below it, about y; the
// foot-sphere centre (kFootX, 0, kFootZ) from the knee.
struct LegGeometry {
  static constexpr double kHipX = 0.164, kHipY = 0.042, kAbadToHip = 0.094, kThigh = 0.12;
  static constexpr double kFootX = 0.0055, kFootZ = -0.17391;
  static constexpr double kFootRadius = 0.019;  // a stance foot's centre is this high above flat ground
};

// The trunk's centre of mass (the trunk body's inertial pos).
struct TrunkGeometry {
  static constexpr double kComX = 0.0273, kComY = -0.000242, kComZ = 0.0143;
};
inline const Eigen::Vector3d kTrunkCom(TrunkGeometry::kComX, TrunkGeometry::kComY, TrunkGeometry::kComZ);

}  // namespace set
