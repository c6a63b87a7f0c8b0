#pragma once
// Policy I acceptance trials (issue "Policy I"): velocity and yaw tracking, randomized episodes,
// pushes, falls and the reset policy. Truth is read here for metrics only, never by the policy.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/parallel_for.h"
#include "engine/robot/episode.h"

namespace set {

struct TrialSetup {
  EngineConfig engine;
  PolicyConfig policy;
  std::string estimator = "truth";  // the driver: truth | none
};

struct TrackingResult {
  double rmse_vx = 0, rmse_vy = 0, rmse_yaw = 0;  // stride-averaged, after the first second
  bool fell = false;
};
// A constant command held for seconds (trial starts in Locomotion, standing).
TrackingResult run_tracking_trial(const TrialSetup& setup, const Command& command, uint64_t seed,
                                  double seconds = 11.0);

struct EpisodeResult {
  bool fell = false;
  int false_resets = 0;    // reset-policy triggers while the true trunk CoM is above h_walk
  int reset_triggers = 0;
  double rmse_vx = 0, rmse_vy = 0, rmse_yaw = 0;  // over the settled parts of the segments
};
// seconds of random commands, each held 2–5 s, drawn across the command ranges.
EpisodeResult run_random_episode(const TrialSetup& setup, uint64_t seed, double seconds = 20.0);

struct PushResult {
  bool survived = false;
};
// Trotting at a random moderate command, a push of dv (world, m/s of whole-robot velocity) over
// 0.1 s; survived = no fall within 3 s.
PushResult run_push_trial(const TrialSetup& setup, const std::array<double, 3>& dv, uint64_t seed);

struct RecoveryResult {
  bool fell = false;       // the strong push knocked it over: lying on the ground for 0.3 s
  bool triggered = false;  // the reset policy started
  bool stood = false;      // back in Locomotion, upright, at walking height within 8 s of the fall
  double time_to_stand = 0;
};
RecoveryResult run_fall_recovery_trial(const TrialSetup& setup, uint64_t seed);

// A fall, for metrics: trunk CoM below 0.12 m or tilted past 60°.
bool has_fallen(const Sim& sim);
// has_fallen outside a skill: a flip tilts past 60° on purpose, so only outside one does it count.
bool has_fallen_outside_skill(const Episode& episode);
// Lying on the ground: fallen with the trunk CoM below 0.2 m (a roll or a flip that lands on the
// feet is not).
bool is_lying(const Sim& sim);
// Back on its feet: walking (Locomotion), not fallen, the trunk CoM above 0.2 m.
bool is_back_on_feet(const Episode& episode);
// Times the current spell of lying, tick by tick: a fall is one that lasts 0.3 s.
struct LyingClock {
  double since = -1;  // s, when the current spell began; -1 while not lying
  // Follows one tick; true once the current spell has lasted 0.3 s.
  bool update(bool lying, double t) {
    since = lying ? (since < 0 ? t : since) : -1;
    return since >= 0 && t - since >= 0.3;
  }
};

}  // namespace set
