#pragma once
// The raw record of one evaluation trial (one scenario episode with one driver), written one per
// line to trials.jsonl: sums of squared errors and tick counts per estimator, over the whole
// episode and over skill windows, the tracking sums, skill and reset events. Every figure of
// results.json and report.md is a function of these records (engine/lab/evaluation/eval_results.h).
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace set {

// Error histogram of one target: kBins equal bins over [-limit, limit]; outside counts in the ends.
struct ErrorHistogram {
  static constexpr int kBins = 40;
  double limit = 1;
  std::array<int64_t, kBins> counts{};
  void add(double error);
};

// Σ (estimate − truth)² per target h, vx, vy, vz and the ticks summed.
struct SquaredErrors {
  std::array<double, 4> sum{};
  int64_t ticks = 0;
  void add(const std::array<double, 4>& estimate, const std::array<double, 4>& truth);
  void add(const SquaredErrors& other);  // another trial's sums and ticks
  std::array<double, 4> rmse() const;
};

struct EstimatorErrors {
  std::string name;            // as listed ("set", "kf") or a teacher-forced twin ("set/tf")
  SquaredErrors whole, window;  // whole episode, skill windows (both up to the first fall)
  std::array<ErrorHistogram, 4> histogram;  // whole episode
  double faulted_at = -1;  // s of scenario time of its first non-finite estimate (scored up to it), else -1
};

// What became of one skill request of a scenario trial: outcome is "success" or why not, the
// first that applies of "not started" (refused, or never ran), "no landing", "no verdict" (the
// scenario ended before it), "fell" (a fall before the verdict, this skill's or an earlier one's),
// then skill_verdict's "not in locomotion", "body on the floor", "rotation", "heading".
inline constexpr const char* kSkillOutcomes[] = {"success",           "not started", "no landing",
                                                 "no verdict",        "fell",        "not in locomotion",
                                                 "body on the floor", "rotation",    "heading"};

struct SkillOutcome {
  double requested_at = 0;  // s of scenario time
  std::string outcome;
  std::string skill;        // the skill's name (jump, backflip, ...)
  double rotation_deg = 0;  // a flip's turn at the verdict (0 for a jump or without a verdict)
  double heading_deg = 0;   // |heading change| at the verdict
  double apex_m = 0;        // highest true trunk-CoM height while the skill ran (0 if it never started)
  bool trunk_contact = false;  // a body but the feet touched the floor between take-off and landing
  double flight_s = 0;         // s from take-off (its flight phase) to landing; 0 if it never flew and landed
};

// The trial's domain-randomization draw (the nominal robot's values when randomization is off).
struct TrialDomain {
  double friction = 0, payload_mass = 0, motor_strength = 1, kp_scale = 1;
};

struct TrialLog {
  std::string task, driver;  // driver: the estimator driving the policy
  std::string condition = "nominal";  // nominal: configured noise; stress: the Table III stand-in
  int index = 0;             // trial index within the run
  uint64_t seed = 0;         // the episode seed
  TrialDomain domain;
  std::vector<EstimatorErrors> estimators;
  std::array<double, 3> tracking_sum{};  // Σ squared stride-averaged error: vx, vy, yaw rate
  int64_t tracking_ticks = 0;
  int skill_requests = 0;   // skill events in the scenario
  int skill_started = 0;    // the policy took them
  int skill_successes = 0;  // landed, in Locomotion 2 s later with no fall, heading within 20°
  bool fell = false;        // fallen (trunk CoM below 0.12 m or tilt past 60°, outside a skill)
  double fell_at = -1;      // s of scenario time
  int reset_triggers = 0;
  int false_resets = 0;     // reset-policy triggers with the true trunk CoM above h*_walk
  bool missed_reset = false;  // fell and the reset policy did not trigger within 2 s
  bool stood_up = false;      // fell and was back in Locomotion, upright, within 8 s
  bool diverged = false;      // the simulation blew up: the trial ended there
  std::vector<SkillOutcome> skill_outcomes;  // one per skill request, in request order
  // Why the trial failed without a fall, "" if it did not: the simulation diverged, the driver's
  // estimate was not finite (the trial ended there), or the robot was off the ground at the end.
  std::string failure;

  const EstimatorErrors* find(const std::string& name) const;
};

nlohmann::json to_json(const TrialLog& log);
TrialLog trial_log_from_json(const nlohmann::json& json);  // throws std::runtime_error on a bad record

}  // namespace set
