// Skills one after another: a skill asked for soon after the last one landed waits until
// Locomotion has turned back the heading that one changed, then runs and lands, never falls.
#include <gtest/gtest.h>

#include <cmath>

#include "common/paths.h"
#include "engine/lab/evaluation/skill_trials.h"
#include "engine/policy/skill_table.h"

namespace set {
namespace {

struct Chain {
  std::string second_refused;  // "" if the second request was accepted
  bool second_started = false, second_landed = false;
  double wait = -1;  // s from the second request to its start
  int reset_triggers = 0;
  bool fell = false;
  double heading_error = 0;  // rad: the heading after both, against the heading before the first
};

// Runs at 0.8 m/s, asks for first (without a height), and `delay` s after it is back in
// Locomotion for second (without a height); watches until 2.5 s after the second landed.
Chain run_chain(Skill first, Skill second, double delay, uint64_t seed) {
  const TrialSetup setup = load_trial_setup(project_root());
  const TrialRules& rules = trial_rules(setup.engine.root);
  Episode episode(setup.engine, setup.policy);
  episode.add_builtin_estimator("truth");
  episode.reset(seed);
  Command c;
  c.vx = 0.8;
  episode.set_command(c);
  const Sim& sim = episode.sim();
  const Policy& policy = episode.policy();
  Chain r;
  while (sim.time() < 2.0) episode.tick();
  const double yaw_before = trunk_yaw(sim);
  EXPECT_EQ(episode.request_skill(first), "") << skill_name(first);
  bool left = false;
  double landed = -1, asked = -1, second_landed_at = -1;
  while (sim.time() < 14.0) {
    const bool row = episode.tick();
    if (row && episode.last_row().reset_triggered) ++r.reset_triggers;
    r.fell |= has_fallen_outside_skill(episode, rules.fall);
    const bool in_skill = policy.state() == StateId::Skill;
    left |= in_skill;
    if (left && landed < 0 && policy.state() == StateId::Locomotion) landed = sim.time();
    if (landed >= 0 && asked < 0 && sim.time() >= landed + delay) {
      asked = sim.time();
      r.second_refused = episode.request_skill(second);
      if (!r.second_refused.empty()) break;
    }
    if (asked >= 0 && in_skill && !r.second_started) r.second_started = true, r.wait = sim.time() - asked;
    if (r.second_started && !in_skill && second_landed_at < 0) r.second_landed = true, second_landed_at = sim.time();
    if (second_landed_at >= 0 && sim.time() > second_landed_at + 2.5) break;
  }
  r.heading_error = std::abs(wrap_angle(trunk_yaw(sim) - yaw_before));
  return r;
}

TEST(SkillChain, ASkillAskedForHalfASecondAfterALandingIsCarriedOutOrRefusedWithAReasonNeverAFall) {
  const struct {
    Skill first, second;
  } pairs[] = {{Skill::Jump, Skill::Backflip}, {Skill::Backflip, Skill::Jump}, {Skill::Jump, Skill::Jump}};
  for (const auto& p : pairs)
    for (uint64_t seed : {11u, 12u}) {
      SCOPED_TRACE(std::string(skill_name(p.first)) + " then " + skill_name(p.second) + ", seed " +
                   std::to_string(seed));
      const Chain r = run_chain(p.first, p.second, 0.5, seed);
      EXPECT_FALSE(r.fell);
      EXPECT_EQ(r.reset_triggers, 0);
      if (!r.second_refused.empty()) continue;  // refused, with its reason: never accepted and dropped
      EXPECT_TRUE(r.second_started);
      EXPECT_TRUE(r.second_landed);
      EXPECT_LT(r.heading_error, 20.0 * M_PI / 180) << "both turned back to the heading before the first";
    }
}

TEST(SkillChain, TheSecondSkillWaitsForLocomotionToTurnBackTheFirstsHeadingChange) {
  // The jump's push turns the heading by tens of degrees, which Locomotion turns back in about a
  // second: a backflip asked for at the landing starts only once that is done.
  const Chain now = run_chain(Skill::Jump, Skill::Backflip, 0.0, 11);
  const Chain later = run_chain(Skill::Jump, Skill::Backflip, 1.5, 11);
  ASSERT_EQ(now.second_refused, "");
  ASSERT_EQ(later.second_refused, "");
  ASSERT_TRUE(now.second_started && later.second_started);
  EXPECT_GT(now.wait, later.wait + 0.2) << "asked for at the landing, it waits for the turn back";
  EXPECT_TRUE(now.second_landed);
  EXPECT_FALSE(now.fell);
  EXPECT_LT(now.heading_error, 20.0 * M_PI / 180);
}

}  // namespace
}  // namespace set
