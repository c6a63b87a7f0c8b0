#pragma once
// configs/evaluation/locomotion.json: what eval --suite locomotion (the Policy I table) runs and
// the bars it is held to. Commands are (vx m/s, vy m/s, yaw rate rad/s).
#include <array>
#include <filesystem>
#include <vector>

#include "engine/policy/command.h"

namespace set {

struct LocomotionSuiteConfig {
  // Velocity tracking: each command held `seconds`, the RMSE counted after `settle`; each command
  // runs trials / trials_per_seed seeds (at least one).
  struct Tracking {
    double seconds = 0, settle = 0;  // s
    int trials_per_seed = 1;
    std::vector<Command> vx;        // forward commands: the vx row (median and worst)
    std::vector<Command> vy;        // lateral commands: the vy row
    Command fast;                   // the fast-run report row
    std::vector<Command> yaw_rate;  // turning commands: the yaw-rate row
  } tracking;
  // Randomized episodes: commands drawn across the command ranges, each held a time drawn from
  // hold_seconds, tracking counted `settle` after each change.
  struct Episodes {
    double seconds = 0, settle = 0;  // s
    std::array<double, 2> hold_seconds{};
  } episodes;
  // Pushes: trotting at a command drawn from vx, vy, yaw_rate, a push dv (world, m/s of
  // whole-robot velocity, taken in turn) at a time drawn from `at`, over `duration`; survived = no
  // fall within `survive` s.
  struct Pushes {
    std::vector<std::array<double, 3>> dv;  // m/s
    std::array<double, 2> vx{}, vy{}, yaw_rate{}, at{};
    double duration = 0, survive = 0;  // s
  } pushes;
  // Induced falls: walking at vx, a sideways shove of dv (m/s) and a roll torque (N·m) over
  // `duration` at a time drawn from `at`; followed for `watch` s; stood: the trial rules'
  // (FallRule::stand_within).
  struct Falls {
    std::array<double, 2> vx{}, at{}, dv{}, roll_torque{};
    double duration = 0, watch = 0;  // s
  } falls;
  // The pass bars printed in the table.
  struct Bars {
    double vx_rmse = 0, vy_rmse = 0;  // m/s, at most
    double yaw_rate_rmse = 0;         // rad/s, at most
    int tracking_falls = 0, episode_falls = 0, false_resets = 0;  // at most
    double pushes_survived = 0, stood_after_falls = 0;             // fractions, at least
  } bars;
};

// Throws ConfigError naming file and key.
LocomotionSuiteConfig load_locomotion_suite_config(const std::filesystem::path& file);
// root/configs/evaluation/locomotion.json, read once per process.
const LocomotionSuiteConfig& locomotion_suite_config(const std::filesystem::path& root);

}  // namespace set
