#pragma once
// The names of o's 47 values, in o's order (estimator/types.h gives the offsets):
//   omega_x, omega_y, omega_z             body angular velocity, rad/s
//   gravity_x, gravity_y, gravity_z       projected gravity in the body frame (unit vector)
//   q_<leg>_<joint>                       joint positions, rad (legs FR, FL, RR, RL; joints abad, hip, knee)
//   qd_<leg>_<joint>                      joint velocities, rad/s
//   foot_<leg>_x, _y, _z                  feet relative to the trunk, body frame, m
//   cmd_vx, cmd_vy, cmd_yaw_rate, cmd_jump_height, cmd_jump
// and of o''s 4: h, vx, vy, vz. Contracts of estimators written outside the project name their
// inputs and outputs with these (estimator/torch/torch_contract.h).
#include <array>
#include <string>

#include "estimator/types.h"

namespace set {

const std::array<std::string, kObsDim>& observation_names();
const std::array<std::string, kPrivDim>& privileged_names();
// The index of a name among observation_names(), -1 when it is none of them.
int observation_index(const std::string& name);

}  // namespace set
