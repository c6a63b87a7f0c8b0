#pragma once
// What the policy asks of the joints, held between policy ticks; the actuator model
// (engine/robot/actuator.h) turns it into torques at physics rate.
#include <array>

#include "estimator/types.h"

namespace set {

struct JointTargets {
  std::array<double, kNumJoints> q{}, qd{}, tau_ff{};
  std::array<double, kNumJoints> kp{}, kd{};  // N·m/rad, N·m·s/rad
};

}  // namespace set
