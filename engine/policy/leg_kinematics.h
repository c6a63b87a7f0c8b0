#pragma once
// Analytic kinematics of one CyberDog2 leg in the trunk frame (research/cyberdog2.md §3):
// abad axis at (±0.164, ±0.042, 0) about x; hip joint 0.094 outward, about y; knee 0.12 below,
// about y; foot-sphere centre (0.0055, 0, −0.17391) from the knee. URDF signs (hip > 0, knee < 0).
// Policy-side model math: it runs on measured q only, never on the simulator's state.
#include <array>

#include <Eigen/Dense>

namespace set {

struct LegGeometry {
  static constexpr double kHipX = 0.164, kHipY = 0.042, kAbadToHip = 0.094, kThigh = 0.12;
  static constexpr double kFootX = 0.0055, kFootZ = -0.17391, kFootRadius = 0.019;
};

// Trunk-frame position of the abad axis of leg (FR, FL, RR, RL).
Eigen::Vector3d hip_position(int leg);
// Foot-sphere centre in the trunk frame for leg joint angles q (abad, hip, knee).
Eigen::Vector3d foot_position(int leg, const Eigen::Vector3d& q);
// d foot / d q (3×3), trunk frame.
Eigen::Matrix3d foot_jacobian(int leg, const Eigen::Vector3d& q);
// Joint angles that put the foot-sphere centre at foot (trunk frame), knee bent backwards
// (knee < 0). Unreachable targets are pulled onto the reachable shell. Returns the angles.
Eigen::Vector3d leg_inverse_kinematics(int leg, const Eigen::Vector3d& foot);

}  // namespace set
