#pragma once
// Joint targets shared by the skills: a leg held by PD at joint angles, and a stance that pushes
// with the balance controller's forces while the other legs hold given foot positions.
#include <array>

#include <Eigen/Dense>

#include "engine/policy/joint_targets.h"
#include "engine/policy/balance_controller.h"

namespace set {

// Writes leg's three joints of t: PD towards q and qd with gains kp, kd, no feed-forward.
void set_leg_pd(JointTargets& t, int leg, const Eigen::Vector3d& q, const Eigen::Vector3d& qd,
                const std::array<double, 3>& kp, const std::array<double, 3>& kd);

// Stance legs push with the balance controller's forces for target (damped towards the joint rate
// that keeps the foot still on the ground); the others hold held_feet (trunk frame) with kp, kd.
JointTargets stance_targets(const BalanceController& balance, const RobotView& view, const BodyTarget& target,
                            const std::array<bool, kNumLegs>& stance,
                            const std::array<Eigen::Vector3d, kNumLegs>& held_feet,
                            const std::array<double, 3>& stance_kd, const std::array<double, 3>& kp,
                            const std::array<double, 3>& kd);

}  // namespace set
