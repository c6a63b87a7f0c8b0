#pragma once
// The trajectory optimizer's view of a flip plan (set-inspector tune --method trajopt): a plan
// whose push tracks dense knots of joint targets with feed-forward torques and a PD share per knot
// (FlipGroup::target, gain), for the lead and pivot leg groups, as one vector with bounds. Abad
// joints are searched for the sideflip (they throw the trunk sideways and tuck the legs in under
// the roll) and held for the backflip.
#include <array>
#include <vector>

#include "engine/policy/flip_config.h"

namespace set {

// The plan with a dense push of `knots` knots: a plan without targets gets its torque knots
// resampled (the same piecewise-linear torques), targets at the crouch pose and no PD share, so it
// pushes as before; a plan with targets and that many knots is returned as it is.
FlipConfig dense_flip_plan(const FlipConfig& config, int knots);

// Layout: crouch_time, push_time, open_turn, open_lead_time, push_kp, push_kd, then per group
// (lead, pivot): crouch pose, per knot target, torque and gain, tuck pose, land pose (poses and
// knots with abad for a sideflip, hip and knee for a backflip). Needs a plan with targets.
std::vector<double> dense_plan_vector(const FlipConfig& config);
void set_dense_plan_vector(FlipConfig& config, const std::vector<double>& x);
std::vector<std::array<double, 2>> dense_plan_bounds(const FlipConfig& config, double torque_limit);

}  // namespace set
