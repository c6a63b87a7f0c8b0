#pragma once
// The joint-angle ranges the policy's tuners search, rad, per joint (abad, hip, knee): {min, max}.
// The model's own limits (assets/cyberdog2.xml), which MuJoCo enforces whatever a pose asks:
// abad ±0.6807; hip −1.3265…2.7925 (front), −0.9774…3.1416 (rear); knee −2.5307…−0.5236.
// Both ranges below give one pose to a front and a rear leg alike; they differ on purpose.
#include <array>

namespace set {

using JointRanges = std::array<std::array<double, 2>, 3>;

// The model's limits, rounded, the hip's reaching the rear legs' (a front hip stops at its own
// limit): the recovery's reach and snap poses (RecoverConfig::bounds).
inline constexpr JointRanges kJointLimits{{{-0.68, 0.68}, {-1.0, 3.1}, {-2.53, -0.52}}};

// Narrower: what every leg allows with a margin (hip above the rear's minimum, below the front's
// maximum), so a flip's crouch, tuck and landing poses never rest on a joint limit
// (flip_plan_bounds).
inline constexpr JointRanges kFlipJointRange{{{-0.68, 0.68}, {-0.9, 2.7}, {-2.5, -0.55}}};

}  // namespace set
