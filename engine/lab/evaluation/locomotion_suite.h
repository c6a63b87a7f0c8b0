#pragma once
// The Policy I table: every acceptance row, measured with one estimator driving.
#include <string>

#include "engine/lab/evaluation/locomotion_suite_config.h"
#include "engine/lab/evaluation/trials.h"

namespace set {

struct LocomotionSuiteOptions {
  int trials = 100;  // randomized episodes, pushes and falls each; tracking: trials / trials_per_seed seeds per command
  uint64_t seed = 1;
  int threads = 2;
  bool progress = true;
};

struct LocomotionSuiteResult {
  std::string estimator;
  int tracking_trials = 0, episodes = 0, push_trials = 0, fall_trials = 0;
  double rmse_vx = 0, rmse_vy = 0;    // |v| ≤ 1.5 m/s commands, median over trials of each command's RMSE
  double rmse_vx_max = 0;             // the worst command at |v| ≤ 1.5
  double rmse_vx_fast = 0;            // at tracking.fast (configs/evaluation/locomotion.json)
  double rmse_yaw = 0;
  int tracking_falls = 0;
  int episode_falls = 0, false_resets = 0;
  int pushes_survived = 0;
  int falls_induced = 0, resets_triggered = 0, stood_up = 0;  // stood up within the trial rules' window
};

LocomotionSuiteResult run_locomotion_suite(const TrialSetup& setup, const LocomotionSuiteOptions& options);
// The table, its bars and row names from the suite's config (configs/evaluation/locomotion.json)
// and the trial rules (the stand-up window).
std::string format_locomotion_table(const LocomotionSuiteConfig& config, const TrialRules& rules,
                                    const std::vector<LocomotionSuiteResult>& results);

}  // namespace set
