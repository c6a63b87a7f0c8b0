#pragma once
// A running flip's plan (configs/skills/{backflip,sideflip}.json), tuned offline by
// `set-inspector tune --skill backflip|sideflip`: poses and feed-forward torque knots for two leg
// groups — the lead legs (those that rise with the turn: the front pair for a backflip, the
// rising side for a sideflip) and the pivot legs (the others). Leg values are (abad, hip, knee),
// rad or N·m, with abad signed outward (+ away from the body's midline), as in the reset policy.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace set {

using LegTriple = std::array<double, 3>;  // abad (outward +), hip, knee

struct FlipGroup {
  LegTriple crouch{0, 1.2, -2.2};      // rad: gathered on all four feet before the push
  std::vector<LegTriple> torque;       // N·m: knots spread evenly over the push, linear between
  // Optional, both or neither, one per torque knot: joint targets (rad) and the share ∈ [0, 1] of
  // push_kp, push_kd on hip and knee with which the push tracks them (abad keeps the pose gains).
  // Without them the push holds abad at the crouch and drives hip and knee by torque alone.
  std::vector<LegTriple> target;
  std::vector<double> gain;
  LegTriple tuck{0, 1.6, -2.4};        // rad: folded in flight
  LegTriple land{0, 0.8, -1.5};        // rad: unfolded for the landing
};

struct FlipConfig {
  int axis = 1;            // body axis of the turn: 0 roll (sideflip), 1 pitch (backflip)
  double direction = -1;   // sign of the turn about that axis (pitch −1: nose up, backwards)
  std::array<double, 2> height_range{0.4, 0.5};  // m: apex targets accepted (the plan is fixed)
  double approach_speed = 0.3;  // m/s: the trot slows to this before the flip starts
  double step_time = 0.12;      // s: the trailing trot pair steps under its hips
  double crouch_time = 0.25;    // s: PD to the crouch pose (with a push_turn: the longest wait for it)
  // rad turned (gyro-integrated) in the crouch that starts the push: a sideflip's crouch tips the
  // trunk over the pivot feet at a rate the robot's strength and gains change; 0: time alone.
  double push_turn = 0.0;
  double push_time = 0.45;      // s: feed-forward torques alone on hip and knee (abad held by PD)
  double push_kp = 0, push_kd = 0;  // hip and knee gains of a push with targets (keys present with them)
  FlipGroup lead, pivot;
  double open_turn = 5.0;       // rad turned (gyro-integrated): unfold for the landing
  // ...or earlier, when the estimated fall (ĥ, world v̂z) reaches the landing height within this.
  double open_lead_time = 0.0;  // s; 0: the turn alone decides
  double pose_kp = 40, pose_kd = 1;  // crouch and the abad hold
  double tuck_kp = 20, tuck_kd = 1, land_kp = 25, land_kd = 1.5;
  double touchdown_height = 0.30;  // m: ĥ below this while falling, unfolded, counts as touchdown
  double max_flight_time = 0.9, landing_time = 0.4;
};

FlipConfig load_flip_config(const std::filesystem::path& file);
void save_flip_config(const FlipConfig& config, const std::filesystem::path& file);
// Throws ConfigError naming the file, the group and the knot where a feed-forward torque of the
// plan lies beyond ±torque_limit (N·m, the robot's: configs/robot.json).
void check_flip_torques(const FlipConfig& config, double torque_limit, const std::string& file);
bool has_push_targets(const FlipConfig& config);  // the push tracks joint targets (FlipGroup::target)

// The tuner's view: the crouch, the push time, every torque knot, the opening turn, the tuck and
// landing poses, as one vector with bounds (torques within ±torque_limit).
std::vector<double> flip_plan_vector(const FlipConfig& config);
void set_flip_plan_vector(FlipConfig& config, const std::vector<double>& x);
std::vector<std::array<double, 2>> flip_plan_bounds(const FlipConfig& config, double torque_limit);

}  // namespace set
