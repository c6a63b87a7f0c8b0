#pragma once
// The policy's parameters (configs/policy/*.json): frozen after tuning, the same for every estimator.
#include <any>
#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "engine/policy/command.h"
#include "engine/policy/flip_config.h"
#include "engine/policy/recover_config.h"
#include "engine/policy/running_jump_config.h"

namespace set {

struct LocomotionConfig {
  double gait_period = 0.3;           // s, one trot cycle
  double duty_walk = 0.5, duty_run = 0.4;  // stance fraction: trot, flying trot
  double run_speed = 1.2;             // m/s: flying trot at or above this commanded speed
  double swing_height = 0.06;         // m
  double touchdown_depth = 0.003;     // m below the ground the swing aims, to land firmly
  double raibert_gain = 0.06;         // s: foothold shift per m/s of velocity error
  double foothold_clamp = 0.25;       // m
  std::array<double, 3> command_accel{2.0, 1.5, 4.0};  // command ramp: m/s², m/s², rad/s²
  double velocity_gain = 4.0;         // 1/s: body acceleration per m/s of velocity error
  double velocity_integral_gain = 8.0;  // 1/s²: integral of the velocity error (drag of stepping)
  double yaw_integral_gain = 20.0;      // 1/s²: integral of the yaw-rate error
  double yaw_accel_limit = 20.0;        // rad/s², clamp of that integral
  double accel_limit = 4.0;           // m/s², horizontal
  double height_kp = 100, height_kd = 15;          // 1/s², 1/s
  std::array<double, 2> attitude_kp{150, 150};     // roll, pitch: 1/s²
  std::array<double, 3> attitude_kd{15, 15, 10};   // roll, pitch, yaw rate: 1/s
  std::array<double, 3> body_inertia{0.07, 0.18, 0.2};  // kg·m², lumped (MPC's numbers)
  double friction = 0.35;             // the force distribution's friction cone
  double max_normal_force = 150;      // N per foot
  double force_regularization = 1e-4;
  double torque_weight = 10;          // weight of the moment rows against the force rows
  std::array<double, 3> swing_kp{30, 30, 30}, swing_kd{1, 1, 1}, stance_kd{0.5, 0.5, 0.5};
};

struct StandConfig {
  double h_walk = 0.2465;             // m: trunk-CoM height at the stand pose, from the model
  double stand_up_time = 1.0, stand_settle_time = 0.5;  // s
  std::array<double, 3> joint_kp{60, 80, 60}, joint_kd{2.5, 2.0, 1.5};
  double reset_cos_threshold = 0.3;   // ε_r: cos(g_p, (0,0,−1)) below this (tilt > ~72°)...
  double reset_hold_time = 0.1;       // ...with ĥ < h_walk, held this long, starts the reset policy
};

struct LearnedWalk;

struct PolicyConfig {
  LocomotionConfig locomotion;
  StandConfig stand;
  RecoverConfig recover;
  JumpConfig jump;
  std::optional<FlipConfig> backflip, sideflip;  // a flip is available when its config file exists
  CommandRange command_range;
  std::array<double, 3> stand_pose{0, 0.8, -1.5};
  double mass = 8.52;                 // kg, the nominal robot
  double torque_limit = 12.0;
  // A learned walking policy (learned_walk.h) runs Locomotion in place of the model-based trot;
  // null: the model-based controller. With it no skill is available.
  std::shared_ptr<const LearnedWalk> learned_walk;
  // The configs of the skills registered with register_skill (skill_table.h), by skill name.
  std::map<std::string, std::any> skill_configs;
};

LocomotionConfig load_locomotion_config(const std::filesystem::path& file);
StandConfig load_stand_config(const std::filesystem::path& file);
// configs/policy/{locomotion,stand}.json, configs/skills/recover.json and each skill's file in the
// skill table (configs/skills/NAME.json) under root (an optional skill's only where its file exists).
PolicyConfig load_policy_config(const std::filesystem::path& root);

}  // namespace set
