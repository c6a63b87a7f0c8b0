#pragma once
// Stance force distribution: the body wrench that tracks velocity, height and attitude, shared
// among the stance feet by regularized least squares within friction cones, mapped to joint
// torques through τ = −Jᵀ f.
#include <array>
#include <optional>

#include <Eigen/Dense>

#include "engine/policy/policy_config.h"
#include "engine/policy/robot_view.h"

namespace set {

struct BodyTarget {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // body frame, m/s (z ignored)
  Eigen::Vector2d accel_bias = Eigen::Vector2d::Zero();  // horizontal feed-forward, m/s²
  double yaw_accel_bias = 0;                              // rad/s²
  double yaw_rate = 0;
  double height = 0.25;
  double roll = 0, pitch = 0;
  std::optional<double> vertical_accel;  // overrides the height servo (m/s², world vertical)
  // A flip's push: this body-frame angular acceleration (rad/s²) about spin_axis (0 roll,
  // 1 pitch) replaces the attitude servo there; the other tilt axis keeps its rate damping only
  // (its angle from gravity means little far from upright).
  int spin_axis = -1;
  double spin_accel = 0;
};

class BalanceController {
 public:
  BalanceController(const LocomotionConfig& config, double mass) : config_(config), mass_(mass) {}
  // Ground reaction forces on the stance feet (body frame, N); swing feet get zero.
  std::array<Eigen::Vector3d, kNumLegs> foot_forces(const RobotView& view, const BodyTarget& target,
                                                    const std::array<bool, kNumLegs>& stance) const;
  // Joint feed-forward torques (12) that make the legs push with those forces.
  static std::array<double, kNumJoints> joint_torques(const RobotView& view,
                                                      const std::array<Eigen::Vector3d, kNumLegs>& forces);

 private:
  LocomotionConfig config_;
  double mass_;
};

}  // namespace set
