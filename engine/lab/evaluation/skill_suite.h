#pragma once
// The Policy II table: per skill, success with its Wilson 95 % interval, apex against target,
// heading kept, and reset-policy triggers during successful skills.
#include <string>
#include <vector>

#include "engine/lab/evaluation/skill_suite_config.h"
#include "engine/lab/evaluation/skill_trials.h"

namespace set {

struct SkillSuiteResult {
  std::string skill, estimator;
  int trials = 0, accepted = 0, successes = 0, resets_in_successes = 0;
  int apex_within_bar = 0;  // apex within ± the suite's apex_error bar of the target
  int trunk_contacts = 0;   // skills whose trunk touched the floor before the landing
  std::array<double, 2> success_ci{0, 1};
  double median_apex_error = 0;  // m, |apex − target|
  double torque_limit = 12;
  // Flips only: as many deliberately failed flips (a torque against the turn early in flight).
  int failed_trials = 0, failed_fell = 0, failed_stood = 0, failed_triggers_in_air = 0;
  std::array<double, 2> failed_ci{0, 1};  // Wilson 95 % of stood / fell
};

SkillSuiteResult run_skill_suite(const TrialSetup& setup, Skill skill, int trials, uint64_t seed, int threads,
                                 bool progress);
// The table, its apex bar from the suite's config (configs/evaluation/skills.json) and the stand-up
// window from the trial rules.
std::string format_skill_table(const SkillSuiteConfig& config, const TrialRules& rules,
                               const std::vector<SkillSuiteResult>& results);

}  // namespace set
