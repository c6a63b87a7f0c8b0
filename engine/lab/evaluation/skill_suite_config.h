#pragma once
// configs/evaluation/skills.json: what eval --suite skills (the Policy II table) runs — the
// run-up before each skill request, how long a skill is followed, the deliberately failed flips —
// the apex bar, and the speeds eval --suite speeds requests each skill at.
#include <array>
#include <filesystem>
#include <vector>

namespace set {

struct SkillSuiteConfig {
  std::array<double, 2> run_speed{};   // m/s: the running command is drawn from here
  std::array<double, 2> request_at{};  // s: the skill is requested at a time drawn from here
  double watch = 0;  // s after the request: the trial ends by then (the verdict: the trial rules')
  // A flip made to fail: early in the flight (after a delay drawn from push_delay), a torque
  // against the turn and a sideways force, over `duration`; followed for `watch` s after the
  // request; stood: the trial rules' (FallRule::stand_within).
  struct FailedFlip {
    std::array<double, 2> push_delay{};      // s
    double duration = 0;                     // s
    std::array<double, 2> counter_torque{};  // N·m
    std::array<double, 2> side_force{};      // N, either side
    double watch = 0;                        // s
  } failed_flip;
  double apex_error_bar = 0;  // m: an apex within ± this of the target counts in the table
  double success_bar = 0;     // the success rate a skill is to reach (drawn in the speed sweep)
  // eval --suite speeds: the running speeds (m/s) each skill is requested at, one row each.
  std::vector<double> sweep_speeds;
};

// Throws ConfigError naming file and key.
SkillSuiteConfig load_skill_suite_config(const std::filesystem::path& file);
// root/configs/evaluation/skills.json, read once per process.
const SkillSuiteConfig& skill_suite_config(const std::filesystem::path& root);

}  // namespace set
