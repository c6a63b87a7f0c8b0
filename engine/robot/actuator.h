#pragma once
// The actuator model at physics rate: PD plus feed-forward, torque clamp, torque-speed curve.
#include <array>

#include "engine/policy/joint_targets.h"
#include "engine/robot/config.h"
#include "estimator/types.h"

namespace set {

// Limits the torque a motor can give at joint speed qd: ±torque_limit always, and when motoring
// (torque and speed of the same sign) full torque up to speed_full_torque, falling linearly to 0
// at speed_zero_torque. Braking torque is limited by the clamp only.
double limit_torque(double tau, double qd, const RobotConfig& robot);

// tau = strength · (kp·gain_scale·(q* − q) + kd·gain_scale·(q̇* − q̇) + τ_ff), then limited.
void compute_torques(const JointTargets& t, const double* q, const double* qd, const RobotConfig& robot,
                     double strength, double kp_scale, double kd_scale, double* tau_out);

}  // namespace set
