#include "engine/lab/tuning/flip_objective.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/random.h"
#include "engine/policy/skill_table.h"

namespace set {

FlipScore score_flip(const TrialSetup& setup, Skill skill, const FlipConfig& config, int trials, uint64_t seed) {
  TrialSetup with_plan = setup;
  if (!is_flip(skill)) throw std::invalid_argument(std::string("score_flip needs a flip, not ") + skill_name(skill));
  with_plan.policy.*skill_entry(skill).flip = config;
  FlipScore s;
  int successes = 0;
  for (int i = 0; i < trials; ++i) {
    const SkillTrialResult r = run_skill_trial(with_plan, skill, derive_seed("tune-flip", seed, i));
    const bool clean = r.success && !r.trunk_contact;
    successes += clean;
    s.trunk_contact_rate += static_cast<double>(r.trunk_contact) / trials;
    s.mean_rotation += r.rotation / trials;
    const double turn_error = std::min(std::abs(r.rotation - 2 * M_PI) / M_PI, 1.0);
    s.score += (clean + 0.5 * (1 - turn_error) + 0.25 * std::max(0.0, r.upright_after)) / trials;
  }
  s.success_rate = trials ? static_cast<double>(successes) / trials : 0;
  return s;
}

}  // namespace set
