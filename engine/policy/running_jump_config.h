#pragma once
// The running jump's parameters (configs/skills/jump.json).
#include <array>
#include <filesystem>

namespace set {

struct JumpConfig {
  std::array<double, 2> height_range{0.3, 0.5};  // m, trunk-CoM apex targets accepted
  double crouch_height = 0.2, crouch_time = 0.1;
  double push_velocity_gain = 40, push_accel_max = 30, push_timeout = 0.3;
  double leg_extension_limit = 0.285;  // m, hip to foot centre: stop pushing
  double landing_foot_height = 0.23;   // m below the hip, legs ready to land
  double tuck_foot_height = 0.17;      // m below the hip, legs tucked on the way up
  std::array<double, 3> flight_kp{40, 40, 40}, flight_kd{1.5, 1.5, 1.5};
  double touchdown_compression = 0.012;  // m of leg shortening that means a foot landed
  double max_flight_time = 0.8, landing_time = 0.3;
  double max_speed = 1.25;  // m/s: a faster trot slows to this before the jump (turning and side-stepping on)
};
JumpConfig load_jump_config(const std::filesystem::path& file);

}  // namespace set
