#pragma once
// Analytic leg kinematics of the CyberDog2-class robot, in the trunk frame (no MuJoCo):
//   abad axis at (+-0.164, +-0.042, 0) (FR: +x -y, FL: +x +y, RR: -x -y, RL: -x +y), rotates about x;
//   hip joint 0.094 outward in y (-y for right legs), rotates about y;
//   knee 0.12 below the hip joint, rotates about y;
//   foot-sphere centre at (0.0055, 0, -0.17391) from the knee (radius 0.019).
// URDF sign convention (standing: hip > 0, knee < 0); joints per leg abad, hip, knee.
#include <array>

#include <Eigen/Dense>

namespace set {

constexpr double kFootRadius = 0.019;  // m; a stance foot's centre is this high above flat ground
// The trunk's centre of mass in the trunk frame (MuJoCo's ipos of the trunk body).
inline const Eigen::Vector3d kTrunkCom(0.0273, -0.000242, 0.0143);

struct LegKinematics {
  Eigen::Vector3d foot;      // foot-sphere centre relative to the trunk origin, trunk frame, m
  Eigen::Matrix3d jacobian;  // d foot / d (abad, hip, knee)
};

// leg: 0 FR, 1 FL, 2 RR, 3 RL; q: that leg's (abad, hip, knee), rad.
LegKinematics leg_kinematics(int leg, const std::array<double, 3>& q);

}  // namespace set
