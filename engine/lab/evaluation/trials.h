#pragma once
// Policy I acceptance trials (docs/policy.md, "Measuring it"): velocity and yaw tracking, randomized episodes,
// pushes, falls and the reset policy. Truth is read here for metrics only, never by the policy.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "common/parallel_for.h"
#include "common/progress_bar.h"
#include "engine/lab/evaluation/trial_rules.h"
#include "engine/robot/episode.h"

namespace set {

struct TrialSetup {
  EngineConfig engine;
  PolicyConfig policy;
  std::string estimator = "truth";  // the driver: truth | none
};
// Trial i of n (i = 0 … n − 1) on `threads` threads behind a progress bar labelled label (none
// when !progress): results in index order, the same for any thread count.
template <class Result, class Trial>
std::vector<Result> run_trials(int n, int threads, bool progress, const std::string& label, Trial trial) {
  std::vector<Result> results(n);
  if (n == 0) return results;
  ProgressBar bar(progress, label, n);
  parallel_for(n, threads, [&](int i) {
    results[i] = trial(i);
    bar.advance();
  });
  return results;
}

// The shipped configs under root (noise and randomization as configured), with estimator driving.
TrialSetup load_trial_setup(const std::filesystem::path& root, const std::string& estimator = "truth");

struct TrackingResult {
  double rmse_vx = 0, rmse_vy = 0, rmse_yaw = 0;  // stride-averaged, after the first second
  bool fell = false;
};
// A constant command held for the suite's tracking seconds (configs/evaluation/locomotion.json;
// the trial starts in Locomotion, standing).
TrackingResult run_tracking_trial(const TrialSetup& setup, const Command& command, uint64_t seed);

struct EpisodeResult {
  bool fell = false;
  int false_resets = 0;    // reset-policy triggers while the true trunk CoM is above h_walk
  int reset_triggers = 0;
  double rmse_vx = 0, rmse_vy = 0, rmse_yaw = 0;  // over the settled parts of the segments
};
// The suite's episode seconds of random commands drawn across the command ranges, each held a
// time from its hold_seconds (configs/evaluation/locomotion.json "episodes").
EpisodeResult run_random_episode(const TrialSetup& setup, uint64_t seed);

struct PushResult {
  bool survived = false;
};
// Trotting at a random moderate command, a push of dv (world, m/s of whole-robot velocity);
// survived = no fall soon after (configs/evaluation/locomotion.json "pushes").
PushResult run_push_trial(const TrialSetup& setup, const std::array<double, 3>& dv, uint64_t seed);

struct RecoveryResult {
  bool fell = false;       // the strong push knocked it over: lying on the ground (FallRule)
  bool triggered = false;  // the reset policy started
  bool stood = false;      // back in Locomotion, upright, at walking height within the suite's stand_within
  double time_to_stand = 0;  // s
};
RecoveryResult run_fall_recovery_trial(const TrialSetup& setup, uint64_t seed);

// A fall, for metrics: trunk CoM too low or tilted too far (FallRule).
bool has_fallen(const Sim& sim, const FallRule& rule);
// has_fallen outside a skill: a flip tilts past 60° on purpose, so only outside one does it count.
bool has_fallen_outside_skill(const Episode& episode, const FallRule& rule);
// Lying on the ground: fallen with the trunk CoM below the rule's lying_height (a roll or a flip
// that lands on the feet is not).
bool is_lying(const Sim& sim, const FallRule& rule);
// Back on its feet: walking (Locomotion), not fallen, the trunk CoM above the rule's lying_height.
bool is_back_on_feet(const Episode& episode, const FallRule& rule);
// Times the current spell of lying, tick by tick: a fall is one that lasts the rule's lying_seconds.
struct LyingClock {
  explicit LyingClock(const FallRule& rule) : seconds(rule.lying_seconds) {}
  double seconds;     // s: a spell this long is a fall
  double since = -1;  // s, when the current spell began; -1 while not lying
  // Follows one tick; true once the current spell has lasted `seconds`.
  bool update(bool lying, double t) {
    since = lying ? (since < 0 ? t : since) : -1;
    return since >= 0 && t - since >= seconds;
  }
};

}  // namespace set
