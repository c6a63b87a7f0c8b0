#pragma once
// The one analytic model of a CyberDog2 leg, in the trunk frame (no MuJoCo): forward kinematics,
// its Jacobian and the inverse, of measured joint angles only, never of the simulator's state.
// The Kalman filter (estimator/kf) and the policy (engine/policy) both use it; the geometry is
// estimator/robot_geometry.h. Legs 0 FR, 1 FL, 2 RR, 3 RL; joints per leg (abad, hip, knee), rad,
// URDF signs (standing: hip > 0, knee < 0).
#include <array>

#include <Eigen/Dense>

#include "estimator/robot_geometry.h"

namespace set {

// Trunk-frame position of the abad axis of leg, m.
Eigen::Vector3d hip_position(int leg);
// Foot-sphere centre in the trunk frame for leg joint angles q, m.
Eigen::Vector3d foot_position(int leg, const Eigen::Vector3d& q);
// d foot / d q (3×3), trunk frame, m/rad.
Eigen::Matrix3d foot_jacobian(int leg, const Eigen::Vector3d& q);
// The same map as foot_position and foot_jacobian in one pass, by composing the joint rotations:
// the Kalman filter's form. The two forms agree to rounding, not bit for bit, and each consumer's
// results are pinned by the behaviour logs (eval --seed), so both stay until those are renewed.
struct LegKinematics {
  Eigen::Vector3d foot;      // foot-sphere centre, trunk frame, m
  Eigen::Matrix3d jacobian;  // d foot / d (abad, hip, knee), m/rad
};
LegKinematics leg_kinematics(int leg, const std::array<double, 3>& q);
// Joint angles that put the foot-sphere centre at foot (trunk frame), knee bent backwards
// (knee < 0). Unreachable targets are pulled onto the reachable shell. Returns the angles.
Eigen::Vector3d leg_inverse_kinematics(int leg, const Eigen::Vector3d& foot);

}  // namespace set
