#pragma once
// Domain randomization drawn at reset (configs/randomization.json).
#include <array>
#include <cstdint>

#include <mujoco/mujoco.h>

#include "common/random.h"
#include "engine/robot/config.h"
#include "engine/robot/robot.h"

namespace set {

struct DomainSample {
  double friction = 0.7;
  double payload_mass = 0;
  std::array<double, 3> payload_com_shift{};
  double motor_strength = 1, kp_scale = 1, kd_scale = 1;
  std::array<double, 3> gyro_bias{}, accel_bias{};
};

// The nominal robot when randomization is disabled.
DomainSample draw_domain(const RandomizationConfig& config, Rng& rng);

// Writes the sample into m, starting from the unrandomized base model each time.
void apply_domain(const DomainSample& s, const mjModel* base, mjModel* m, mjData* d, const RobotIndex& index);

}  // namespace set
