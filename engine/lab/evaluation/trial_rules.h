#pragma once
// configs/evaluation/trials.json: the rules every trial is judged by — what a fall is, when a
// skill succeeded, and the windows of the scenario trials (eval --scenario, eval --suite paper).
#include <filesystem>

namespace set {

// A fall, for metrics: the trunk CoM below min_height or tilted past 60° (the trunk's z axis has
// a world-z component below min_upright = cos 60°). Lying: fallen with the trunk CoM below
// lying_height; back on its feet: walking, not fallen, above it. A fall that counts is lying for
// lying_seconds (a roll or a flip that lands on the feet is not one). Stood up: back on its feet
// within stand_within of the fall.
struct FallRule {
  double min_height = 0;     // m
  double min_upright = 0;    // cos(tilt)
  double lying_height = 0;   // m
  double lying_seconds = 0;  // s
  double stand_within = 0;   // s
};

// A landed skill succeeded when, verdict_after_landing after touchdown, it is back in Locomotion
// with no fall, a flip has turned 360° within turn_tolerance and the heading has changed by at
// most heading_tolerance.
struct SkillSuccessRule {
  double turn_tolerance = 0;         // rad (30°)
  double heading_tolerance = 0;      // rad (20°)
  double verdict_after_landing = 0;  // s
};

// The scenario trials' windows, all in s.
struct ScenarioTrialWindows {
  double window_after_touchdown = 0;  // the skill window ends this long after touchdown (docs/evaluation.md)
  double window_if_no_touchdown = 0;  // ... or this long after the request when it never lands
  double trigger_before_fall = 0;     // a reset trigger this long before the fall still answers it
  double reset_within = 0;            // from a fall to the reset policy's trigger
  double airborne_at_end = 0;         // no foot on the ground this long at the end: the trial failed
};

struct TrialRules {
  FallRule fall;
  SkillSuccessRule skill_success;
  ScenarioTrialWindows scenario;
};

TrialRules load_trial_rules(const std::filesystem::path& file);  // throws ConfigError naming file and key
// root/configs/evaluation/trials.json, read once per process.
const TrialRules& trial_rules(const std::filesystem::path& root);

}  // namespace set
