#pragma once
// How well a reset policy works: from lying on the side, on the back, and after a real fall
// from a strong push (in turn), with
// noise and randomization on and truth driving, the share of trials back on its feet in
// Locomotion within the time limit, minus a small penalty for the time it took, plus a small
// reward for how close to upright it got.
#include <cstdint>

#include "engine/lab/evaluation/trials.h"

namespace set {

struct RecoverScore {
  double score = 0;
  double success_rate = 0;
  double mean_time = 0;  // s, of the successful trials
  double mean_best_upright = 0;  // best cos(tilt) reached per trial: shapes the search before any success
};

// falls_only: every trial is a pushed fall (the messy states the reset policy meets in use).
RecoverScore score_recover(const TrialSetup& setup, const RecoverConfig& config, int trials, uint64_t seed,
                           double time_limit = 8.0, bool falls_only = false);

struct RecoverTrial {
  double time_to_stand = -1;  // s, or < 0 if it did not stand in time
  double best_upright = -1;   // the largest cos(tilt) reached
};
// One trial: starts in pose with the policy in Recover.
RecoverTrial recover_trial(const TrialSetup& setup, const RecoverConfig& config, InitialPose pose, uint64_t seed,
                           double time_limit);

}  // namespace set
