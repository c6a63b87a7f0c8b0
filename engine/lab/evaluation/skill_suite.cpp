#include "engine/lab/evaluation/skill_suite.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "common/random.h"
#include "engine/lab/evaluation/skill_suite_config.h"
#include "engine/lab/evaluation/wilson.h"
#include "engine/policy/skill_table.h"

namespace set {

SkillSuiteResult run_skill_suite(const TrialSetup& setup, Skill skill, int trials, uint64_t seed, int threads,
                                 bool progress) {
  const std::string name = skill_name(skill), tag = " (" + setup.estimator + ")";
  const auto results = run_trials<SkillTrialResult>(trials, threads, progress, name + tag, [&](int i) {
    return run_skill_trial(setup, skill, derive_seed("eval-" + name, seed, i));
  });
  const int failed_trials = is_flip(skill) ? trials : 0;  // flips made to fail: the reset policy's turn
  const auto failed = run_trials<FailedFlipResult>(
      failed_trials, threads, progress, name + " failed on purpose" + tag,
      [&](int i) { return run_failed_flip_trial(setup, skill, derive_seed("eval-failed-" + name, seed, i)); });
  const SkillSuiteConfig& config = skill_suite_config(setup.engine.root);
  SkillSuiteResult r;
  r.failed_trials = static_cast<int>(failed.size());
  for (const auto& f : failed) {
    r.failed_fell += f.fell;
    r.failed_stood += f.stood;
    r.failed_triggers_in_air += f.triggers_in_air;
  }
  r.failed_ci = wilson_interval(r.failed_stood, r.failed_fell);
  r.skill = skill_name(skill);
  r.estimator = setup.estimator;
  r.trials = trials;
  r.torque_limit = setup.engine.robot.torque_limit;
  std::vector<double> errors;
  for (const auto& t : results) {
    r.accepted += t.accepted;
    r.successes += t.success;
    r.apex_within_bar += std::abs(t.apex - t.target) <= config.apex_error_bar;
    if (t.success) r.resets_in_successes += t.reset_triggers;
    r.trunk_contacts += t.trunk_contact;
    if (t.accepted) errors.push_back(std::abs(t.apex - t.target));
  }
  std::sort(errors.begin(), errors.end());
  r.median_apex_error = errors.empty() ? 0 : errors[errors.size() / 2];
  r.success_ci = wilson_interval(r.successes, r.trials);
  return r;
}

std::string format_skill_table(const SkillSuiteConfig& config, const TrialRules& rules,
                               const std::vector<SkillSuiteResult>& results) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line,
                "| skill | driver | torque limit | success | Wilson 95 %% | apex within ±%.0f cm | median apex error | "
                "resets during successes | trunk on the floor |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
                100 * config.apex_error_bar);
  out << line;
  for (const auto& r : results) {
    std::snprintf(line, sizeof line, "| %s | %s | %.0f N·m | %d / %d | [%.2f, %.2f] | %d / %d | %.3f m | %d | %d / %d |\n",
                  r.skill.c_str(), r.estimator.c_str(), r.torque_limit, r.successes, r.trials, r.success_ci[0],
                  r.success_ci[1], r.apex_within_bar, r.trials, r.median_apex_error, r.resets_in_successes,
                  r.trunk_contacts, r.trials);
    out << line;
  }
  bool any_flip = false;
  for (const auto& r : results) any_flip = any_flip || r.failed_trials > 0;
  if (!any_flip) return out.str();
  std::snprintf(
      line, sizeof line,
      "\nDeliberately failed flips (a torque against the turn early in flight):\n\n"
      "| skill | driver | pushed flips that fell | stood within %g s | Wilson 95 %% | reset triggers in the air |\n"
      "| --- | --- | --- | --- | --- | --- |\n",
      rules.fall.stand_within);
  out << line;
  for (const auto& r : results) {
    if (r.failed_trials == 0) continue;
    std::snprintf(line, sizeof line, "| %s | %s | %d / %d | %d / %d | [%.2f, %.2f] | %d |\n", r.skill.c_str(),
                  r.estimator.c_str(), r.failed_fell, r.failed_trials, r.failed_stood, r.failed_fell, r.failed_ci[0],
                  r.failed_ci[1], r.failed_triggers_in_air);
    out << line;
  }
  return out.str();
}

}  // namespace set
