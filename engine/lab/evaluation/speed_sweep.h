#pragma once
// eval --suite speeds: each skill requested while running at each of the suite's sweep speeds
// (configs/evaluation/skills.json), the same trial seeds at every speed, so that a row differs
// from the next by the speed alone. Success is the trial rules' (engine/lab/evaluation/trial_rules.h).
#include <array>
#include <string>
#include <vector>

#include "engine/lab/evaluation/skill_trials.h"

namespace set {

struct SpeedCell {
  double speed = 0;  // m/s, the running command at the request
  int trials = 0, refused = 0, successes = 0;
  std::array<double, 2> success_ci{0, 1};  // Wilson 95 %
  double rate() const { return trials ? static_cast<double>(successes) / trials : 0; }
};

struct SpeedSweep {
  std::string skill, estimator;
  std::vector<SpeedCell> cells;  // in the config's speed order
};

SpeedSweep run_speed_sweep(const TrialSetup& setup, Skill skill, const std::vector<double>& speeds, int trials,
                           uint64_t seed, int threads, bool progress);
// Markdown: a row per speed, a column per skill (successes / trials and the interval).
std::string format_speed_sweeps(const std::vector<SpeedSweep>& sweeps);

}  // namespace set
