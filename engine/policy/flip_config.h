#pragma once
// A running flip's parameters (configs/skills/{backflip,sideflip}.json).
#include <array>
#include <filesystem>

namespace set {

struct FlipConfig {
  int axis = 1;            // body axis of the turn: 0 roll (sideflip), 1 pitch (backflip)
  double direction = -1;   // sign of the turn about that axis (pitch −1: nose up, backwards)
  std::array<double, 2> height_range{0.4, 0.5};  // m, trunk-CoM apex targets accepted
  double approach_speed = 0.6;  // m/s: the trot slows to this before the flip starts
  double step_time = 0.12;      // s: the trailing trot pair steps under its hips
  double crouch_height = 0.18, crouch_time = 0.1;
  double crouch_tilt = 0;      // rad against the turn (nose down for a backflip): a longer lead stroke
  double launch_spin = 1;      // share of the spin demand kept while the pivot legs push alone
  // Rotate (all four feet): the lead legs (the side that rises) turn the trunk about the pivot
  // legs at angular acceleration towards spin_rate, lifting the CoM at rotate_accel; they let go
  // at lead_release rad or full extension. Launch (pivot legs): vertical acceleration to the
  // take-off speed the apex needs, until full extension or push_timeout.
  double rotate_accel = 5;
  double push_velocity_gain = 40, push_accel_max = 30;
  double spin_rate = 9, spin_gain = 40, spin_accel_max = 150;
  double lead_release = 1.0, push_timeout = 0.4;
  double leg_extension_limit = 0.29;  // m, hip to foot centre
  double tuck_foot_height = 0.15;     // m from the hip, legs folded in flight
  double landing_foot_height = 0.23;  // m from the hip along gravity, legs ready to land
  double open_time = 0.12;            // s before the turn completes: unfold for the landing
  std::array<double, 3> flight_kp{40, 40, 40}, flight_kd{1.5, 1.5, 1.5};
  double touchdown_compression = 0.012;
  double max_flight_time = 0.9, landing_time = 0.2;
};
FlipConfig load_flip_config(const std::filesystem::path& file);

}  // namespace set
