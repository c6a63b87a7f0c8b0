// Policy II rows at small N (the full table: set-inspector eval --suite skills).
#include <gtest/gtest.h>

#include <cstdio>

#include "common/paths.h"
#include "common/random.h"
#include "engine/lab/evaluation/skill_suite.h"
#include "engine/lab/evaluation/wilson.h"

namespace set {

namespace {
TrialSetup truth_setup() {
  return load_trial_setup(project_root());
}

// An episode one tick in, truth driving, with a skill height of h asked.
std::unique_ptr<Episode> episode_asking_height(const TrialSetup& setup, double h) {
  auto episode = std::make_unique<Episode>(setup.engine, setup.policy);
  episode->add_builtin_estimator("truth");
  episode->reset(5);
  episode->tick();
  Command c;
  c.jump_height = h;
  episode->set_command(c);
  return episode;
}

// An episode trotting at vx with a jump height of 0.35 m asked, truth driving, at sim time until.
std::unique_ptr<Episode> episode_running(const TrialSetup& setup, uint64_t seed, double vx, double until) {
  auto episode = std::make_unique<Episode>(setup.engine, setup.policy);
  episode->add_builtin_estimator("truth");
  episode->reset(seed);
  Command c;
  c.vx = vx;
  c.jump_height = 0.35;
  episode->set_command(c);
  while (episode->sim().time() < until) episode->tick();
  return episode;
}
}  // namespace

TEST(RunningJump, LandsBackInLocomotionNearTheTargetApexWithHeadingKept) {
  auto setup = truth_setup();
  std::vector<SkillTrialResult> results(6);
  parallel_for(6, 2, [&](int i) { results[i] = run_skill_trial(setup, Skill::Jump, derive_seed("test-jump", 1, i)); });
  for (const auto& r : results) {
    EXPECT_TRUE(r.accepted);
    EXPECT_TRUE(r.success) << "speed " << r.speed << " target " << r.target;
    EXPECT_NEAR(r.apex, r.target, 0.03);
    EXPECT_FALSE(r.trunk_contact) << "in the air and onto its feet";
    EXPECT_LT(r.heading_change, 20.0 * M_PI / 180.0);
    EXPECT_EQ(r.reset_triggers, 0);
  }
}

TEST(RunningJump, RequestsOutsideLocomotionOrTheHeightRangeAreRefusedWithAReason) {
  auto setup = truth_setup();
  Episode episode(setup.engine, setup.policy);
  episode.add_builtin_estimator("truth");
  episode.reset(5, InitialPose::Stand, StateId::StandUp);
  episode.tick();
  EXPECT_NE(episode.request_skill(Skill::Jump).find("locomotion"), std::string::npos);
  episode.reset(5);
  episode.tick();
  EXPECT_NE(episode.request_skill(Skill::Jump, 0.9).find("outside"), std::string::npos);
  EXPECT_EQ(episode.request_skill(Skill::Jump, 0.35), "");
  EXPECT_NE(episode.request_skill(Skill::Jump).find("already"), std::string::npos);
  EXPECT_NE(episode.request_skill(Skill::Backflip).find("already"), std::string::npos);  // the shipped backflip
}

// The range a refusal names, as the policy words it: "[0.3, 0.4] m".
std::string range_text(const Policy& policy, Skill skill) {
  const auto range = policy.height_range(skill);
  char text[64];
  std::snprintf(text, sizeof text, "[%.3g, %.3g] m", range[0], range[1]);
  return text;
}

TEST(SkillHeight, ARequestWithoutAHeightAimsAtItsOwnSkillsDefaultWhateverTheLastOneAskedFor) {
  auto setup = truth_setup();
  auto episode_ptr = episode_asking_height(setup, 0.35);
  Episode& episode = *episode_ptr;
  const Policy& policy = episode.policy();
  for (Skill skill : {Skill::Jump, Skill::Backflip, Skill::Sideflip}) {
    const auto range = policy.height_range(skill);
    EXPECT_GE(policy.default_height(skill), range[0]) << skill_name(skill);
    EXPECT_LE(policy.default_height(skill), range[1]) << skill_name(skill);
  }
  ASSERT_GT(policy.height_range(Skill::Backflip)[0], policy.height_range(Skill::Jump)[0])
      << "the shipped flips aim higher than the jump: a height shared between them would not fit both";
  EXPECT_EQ(episode.request_skill(Skill::Jump), "");
  EXPECT_DOUBLE_EQ(episode.command().jump_height, policy.default_height(Skill::Jump)) << "cmd[3] carries it";
  EXPECT_DOUBLE_EQ(policy.requested_height(), policy.default_height(Skill::Jump));
  episode.reset(5);
  episode.tick();
  EXPECT_EQ(episode.request_skill(Skill::Backflip), "") << "the jump's height is not the backflip's";
  EXPECT_DOUBLE_EQ(episode.command().jump_height, policy.default_height(Skill::Backflip));
}

TEST(SkillHeight, AnExplicitHeightOutsideTheSkillsOwnRangeIsRefusedNamingThatRange) {
  auto setup = truth_setup();
  auto episode_ptr = episode_asking_height(setup, 0.35);
  Episode& episode = *episode_ptr;
  const double before = episode.command().jump_height;
  const double below_flips = episode.policy().height_range(Skill::Backflip)[0] - 0.05;
  const std::string refused = episode.request_skill(Skill::Backflip, below_flips);
  EXPECT_NE(refused.find("outside backflip's range " + range_text(episode.policy(), Skill::Backflip)),
            std::string::npos)
      << refused;
  EXPECT_EQ(episode.command().jump_height, before) << "a refused request leaves cmd[3] as it was";
  EXPECT_EQ(episode.policy().active_skill(), Skill::None);
  const double above_jump = episode.policy().height_range(Skill::Jump)[1] + 0.05;
  EXPECT_NE(episode.request_skill(Skill::Jump, above_jump).find(range_text(episode.policy(), Skill::Jump)),
            std::string::npos);
  EXPECT_EQ(episode.request_skill(Skill::Jump, below_flips), "") << "in the jump's range, though not the flips'";
}

TEST(RunningJump, SkillsThePolicyLacksAreRefusedNamingTheirConfigFile) {
  auto setup = truth_setup();
  setup.policy.backflip.reset();
  setup.policy.sideflip.reset();
  auto episode_ptr = episode_asking_height(setup, 0.35);
  Episode& episode = *episode_ptr;
  EXPECT_EQ(episode.request_skill(Skill::Backflip),
            "skill 'backflip' is not available: this policy has no configs/skills/backflip.json");
  EXPECT_EQ(episode.request_skill(Skill::Sideflip),
            "skill 'sideflip' is not available: this policy has no configs/skills/sideflip.json");
  EXPECT_EQ(episode.request_skill(Skill::Jump), "");  // the running jump is still there
}

TEST(RunningJump, AFasterTrotSlowsToTheJumpsTopSpeedFirstAndLands) {
  auto setup = truth_setup();
  const double top = setup.policy.jump.max_speed;
  ASSERT_LT(top, 1.5) << "the shipped jump caps its take-off speed below the command box's 1.5 m/s";
  auto episode_ptr = episode_running(setup, 8, 1.5, 3.0);
  Episode& episode = *episode_ptr;
  EXPECT_GT(episode.sim().truth().vx, top + 0.1) << "running faster than the jump's top speed";
  ASSERT_EQ(episode.request_skill(Skill::Jump), "");
  double pending = 0;
  while (episode.policy().state() != StateId::Skill && pending < 3.0) episode.tick(), pending += episode.policy().dt();
  ASSERT_EQ(episode.policy().state(), StateId::Skill) << "the jump started";
  EXPECT_GT(pending, 0.1) << "after slowing down";
  EXPECT_LT(episode.sim().truth().vx, top + 0.15);
  // The running speeds of the command box all land.
  std::vector<SkillTrialResult> results(4);
  parallel_for(
      4, 2, [&](int i) { results[i] = run_skill_trial(setup, Skill::Jump, derive_seed("test-fast-jump", 1, i), 1.5); });
  for (const auto& r : results) EXPECT_TRUE(r.success) << "target " << r.target;
}

TEST(RunningJump, TheShippedBackflipIsAcceptedFromLocomotion) {
  auto setup = truth_setup();
  ASSERT_TRUE(setup.policy.backflip.has_value()) << "configs/skills/backflip.json ships";
  auto episode_ptr = episode_asking_height(setup, 0.45);
  Episode& episode = *episode_ptr;
  EXPECT_EQ(episode.request_skill(Skill::Backflip), "");
}

TEST(RunningJump, JumpSignalIsSetByTheRequestAndClearedByLanding) {
  auto setup = truth_setup();
  auto episode_ptr = episode_running(setup, 6, 0.8, 2.0);
  Episode& episode = *episode_ptr;
  ASSERT_EQ(episode.request_skill(Skill::Jump), "");
  bool signal_seen = false, cleared_after = false;
  while (episode.sim().time() < 4.0) {
    if (episode.tick()) {
      double signal = episode.last_row().observation.cmd(4);
      signal_seen |= signal == 1.0;
      if (signal_seen && signal == 0.0) cleared_after = true;
    }
  }
  EXPECT_TRUE(signal_seen);
  EXPECT_TRUE(cleared_after);
  EXPECT_EQ(episode.policy().state(), StateId::Locomotion);
}

TEST(Wilson, IntervalMatchesKnownValues) {
  auto ci = wilson_interval(95, 100);
  EXPECT_NEAR(ci[0], 0.888, 0.002);
  EXPECT_NEAR(ci[1], 0.978, 0.002);
  ci = wilson_interval(0, 10);
  EXPECT_NEAR(ci[0], 0.0, 1e-12);
  EXPECT_NEAR(ci[1], 0.278, 0.002);
}

}  // namespace set
