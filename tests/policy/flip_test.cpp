// The running flips (engine/policy/flip.*) with their shipped plans (configs/skills/{backflip,
// sideflip}.json): available only with their config, a full turn from a run landing back in
// Locomotion, the phases in order, no reset trigger while flipping, the sideflip's push waiting
// for its turn, the reset policy catching a flip made to fail, and the plan file's round trip and
// errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/paths.h"
#include "engine/lab/evaluation/scenario_run.h"
#include "engine/lab/evaluation/skill_trials.h"
#include "engine/policy/flip_config.h"
#include "engine/robot/episode.h"
#include "tests/lab/eval_support.h"

namespace set {

namespace {

TrialSetup shipped_setup() {
  return load_trial_setup(project_root());
}

// Truth driving, trotting at `vx` from `seed`'s start until sim time `until`.
void trot_until(Episode& episode, uint64_t seed, double vx, double until) {
  episode.add_builtin_estimator("truth");
  episode.reset(seed);
  Command c;
  c.vx = vx;
  c.jump_height = 0.45;
  episode.set_command(c);
  while (episode.sim().time() < until) episode.tick();
}

// The phases a flip goes through from a run, in order of first appearance.
std::vector<std::string> flip_phases(const TrialSetup& setup, Skill skill, uint64_t seed,
                                     int* triggers_while_flipping) {
  Episode episode(setup.engine, setup.policy);
  trot_until(episode, seed, 1.0, 2.5);
  const Sim& sim = episode.sim();
  EXPECT_EQ(episode.request_skill(skill), "");
  std::vector<std::string> phases;
  *triggers_while_flipping = 0;
  while (sim.time() < 7.0) {
    episode.tick();
    if (episode.policy().state() != StateId::Skill) {
      if (!phases.empty()) {
        EXPECT_EQ(episode.policy().skill_report().text.rfind(std::string(skill_name(skill)) + " landed", 0), 0u)
            << episode.policy().skill_report().text;
        break;
      }
      continue;
    }
    const std::string phase = episode.policy().skill_phase();
    if (phases.empty() || phases.back() != phase) phases.push_back(phase);
    *triggers_while_flipping += episode.policy().reset_triggered_this_tick();
  }
  return phases;
}

}  // namespace

TEST(Flip, IsAvailableOnlyWithItsConfigAndRefusedWithTheFileNamedOtherwise) {
  EngineConfig engine = load_engine_config(project_root());
  PolicyConfig policy = policy_config_for(engine);
  ASSERT_TRUE(policy.backflip.has_value()) << "configs/skills/backflip.json is shipped";
  Policy with(policy);
  EXPECT_TRUE(with.skill_available(Skill::Backflip));
  EXPECT_EQ(with.height_range(Skill::Backflip), policy.backflip->height_range);
  policy.backflip.reset();
  Policy without(policy);
  EXPECT_FALSE(without.skill_available(Skill::Backflip));
  EXPECT_NE(without.request_skill(Skill::Backflip, 0.45).find("configs/skills/backflip.json"), std::string::npos);
}

// A backflip from a run at seed 3 goes through every phase in order and never triggers the reset policy.
void expect_backflip_phases_in_order(const TrialSetup& setup) {
  int triggers = -1;
  const auto phases = flip_phases(setup, Skill::Backflip, 3, &triggers);
  const std::vector<std::string> expected{"step", "crouch", "push", "flight", "land", "done"};
  ASSERT_EQ(phases, expected);
  EXPECT_EQ(triggers, 0);
}

TEST(Flip, BackflipRunsItsPhasesInOrderAndNeverTriggersTheResetPolicy) {
  expect_backflip_phases_in_order(shipped_setup());
}

// A push_turn the crouch never reaches (a backflip's crouch barely pitches) leaves the push to the
// crouch time: the flip still runs every phase and lands.
TEST(Flip, APushTurnNeverReachedPushesAtTheCrouchTime) {
  TrialSetup setup = shipped_setup();
  ASSERT_EQ(setup.policy.backflip->push_turn, 0.0) << "the backflip's push starts by time alone";
  setup.policy.backflip->push_turn = 3.0;
  expect_backflip_phases_in_order(setup);
}

// Running flips at fixed seeds (at least `at_least` of them) turn a full circle, land in
// Locomotion with the heading kept, and never trigger the reset policy; `in_the_air`: they also
// succeed, touching the floor with nothing but the feet between take-off and landing. The
// acceptance rate over 100 trials is measured by `eval --suite skills` (docs/evaluation.md), not here.
void expect_most_flips_land(Skill skill, const std::vector<uint64_t>& seeds, int at_least, bool in_the_air) {
  const TrialSetup setup = shipped_setup();
  int landed = 0;
  for (uint64_t seed : seeds) {
    const SkillTrialResult r = run_skill_trial(setup, skill, seed);
    EXPECT_TRUE(r.accepted) << "seed " << seed;
    const bool turned = r.landed && std::abs(r.rotation - 2 * M_PI) < M_PI / 6 && r.heading_change < M_PI / 9;
    const bool ok = in_the_air ? r.success : turned;
    landed += ok;
    if (ok) {
      EXPECT_NEAR(r.rotation, 2 * M_PI, M_PI / 6) << "seed " << seed;
      EXPECT_EQ(r.reset_triggers, 0) << "seed " << seed;
    }
    if (in_the_air && r.success) EXPECT_FALSE(r.trunk_contact) << "seed " << seed;
  }
  EXPECT_GE(landed, at_least) << "of " << seeds.size();
}

TEST(Flip, BackflipFromARunTurnsAFullCircleInTheAirAndRunsOn) {
  expect_most_flips_land(Skill::Backflip, {11, 12, 13, 14, 15, 16, 17, 18}, 8, true);
}

// Asked for while trotting at 1.3 m/s, the backflip starts out of the run: the true forward speed
// stays above 0.8 m/s from the request to the step, and the flip lands back in Locomotion with a
// full turn and nothing but the feet on the floor after take-off.
TEST(Flip, BackflipStartsStraightOutOfARunWithoutSlowingBelow0_8) {
  const TrialSetup setup = shipped_setup();
  for (uint64_t seed : {31, 32, 33}) {
    Episode episode(setup.engine, setup.policy);
    trot_until(episode, seed, 1.3, 3.0);
    const Sim& sim = episode.sim();
    ASSERT_EQ(episode.request_skill(Skill::Backflip), "");
    FlipTurnMeter turn(Skill::Backflip);
    TakeoffContactMeter contact;
    double slowest = 1e9;
    bool started = false, landed = false;
    while (sim.time() < 8.0 && !landed) {
      episode.tick();
      const bool in_skill = episode.policy().state() == StateId::Skill;
      const double yaw = trunk_yaw(sim);
      if (!started && !in_skill)
        slowest = std::min(slowest, std::cos(yaw) * sim.data()->qvel[0] + std::sin(yaw) * sim.data()->qvel[1]);
      started |= in_skill;
      turn.update(sim, in_skill);
      contact.update(sim, in_skill, in_skill ? episode.policy().skill_phase() : "");
      landed = started && !in_skill;
    }
    ASSERT_TRUE(landed) << "seed " << seed;
    EXPECT_GT(slowest, 0.8) << "seed " << seed;
    EXPECT_NEAR(turn.rotation(), 2 * M_PI, M_PI / 6) << "seed " << seed;
    EXPECT_FALSE(contact.touched()) << "seed " << seed;
    EXPECT_EQ(episode.policy().state(), StateId::Locomotion) << "seed " << seed;
  }
}

// The shipped sideflip rolls over the ground more than it flies (docs/policy.md): it is held to
// landing with a full turn, not to the body rule of a success.
TEST(Flip, SideflipFromARunTurnsAFullCircleAndRunsOn) {
  ASSERT_TRUE(shipped_setup().policy.sideflip.has_value()) << "configs/skills/sideflip.json is shipped";
  expect_most_flips_land(Skill::Sideflip, {21, 22, 23, 24, 25, 26, 27, 28}, 8, false);
}

// The sideflip's crouch tips the trunk over the pivot feet at a rate that the motor strength and
// PD gains change. A push at a fixed time came too early for some of the strongest robots, which
// then rolled onto their backs and stopped there (the plan with crouch_time 0.374 s and no
// push_turn: 4 falls and 19 of 24 landed in these trials). The push starts at the plan's
// push_turn instead: the sideflip scenario with the stress range's strongest motors lands every one.
TEST(Flip, SideflipScenarioLandsEveryRequestWithTheStrongestMotors) {
  ScenarioRunSpec spec = eval_test::spec_for("sideflip", {"truth"}, "truth", 12);
  ASSERT_GT(spec.policy.sideflip->push_turn, 0.0) << "the sideflip's push waits for its turn";
  spec.engine.randomization.motor_strength = {1.10, 1.15};
  spec.seed = 1;
  int requests = 0, landed = 0;  // landed with a full turn and the heading kept (the body rule aside)
  for (const TrialLog& log : run_scenario_trials(spec, 2)) {
    EXPECT_FALSE(log.fell) << "trial " << log.index;
    requests += log.skill_requests;
    for (const auto& o : log.skill_outcomes)
      landed += (o.outcome == "success" || o.outcome == "body on the floor") && std::abs(o.rotation_deg - 360) <= 30 &&
                o.heading_deg <= 20;
  }
  EXPECT_EQ(requests, 24);
  EXPECT_EQ(landed, requests);
}

TEST(Flip, AFlipMadeToFailIsCaughtByTheResetPolicyOnTheGroundNotInTheAir) {
  const TrialSetup setup = shipped_setup();
  for (uint64_t seed : {31u, 32u}) {
    const FailedFlipResult r = run_failed_flip_trial(setup, Skill::Backflip, seed);
    ASSERT_TRUE(r.pushed) << "seed " << seed;
    EXPECT_TRUE(r.fell) << "seed " << seed;
    EXPECT_TRUE(r.triggered) << "seed " << seed;
    EXPECT_TRUE(r.stood) << "seed " << seed;
    EXPECT_EQ(r.triggers_in_air, 0) << "seed " << seed;
    EXPECT_EQ(r.report.rfind("backflip failed", 0), 0u) << "the policy says why: " << r.report;
  }
}

TEST(Flip, PlanFileRoundTripsAndItsVectorCoversEveryTunedValue) {
  const FlipConfig shipped = load_flip_config(project_root() / "configs/skills/backflip.json");
  const auto file = std::filesystem::temp_directory_path() / "set_flip_round_trip.json";
  save_flip_config(shipped, file);
  const FlipConfig back = load_flip_config(file);
  EXPECT_EQ(flip_plan_vector(back), flip_plan_vector(shipped));
  EXPECT_EQ(back.lead.torque.size(), shipped.lead.torque.size());
  std::filesystem::remove(file);
  FlipConfig changed = shipped;
  std::vector<double> x = flip_plan_vector(shipped);
  for (double& v : x) v += 0.01;
  set_flip_plan_vector(changed, x);
  EXPECT_EQ(flip_plan_vector(changed), x);
  EXPECT_NE(changed.pivot.torque.back()[2], shipped.pivot.torque.back()[2]);
  EXPECT_EQ(flip_plan_bounds(shipped, 12.0).size(), x.size());
  const FlipConfig sideflip = load_flip_config(project_root() / "configs/skills/sideflip.json");
  save_flip_config(sideflip, file);
  EXPECT_EQ(load_flip_config(file).push_turn, sideflip.push_turn);
  std::filesystem::remove(file);
}

TEST(Flip, ConfigErrorsNameTheFileAndTheKey) {
  const auto file = std::filesystem::temp_directory_path() / "set_flip_bad.json";
  auto expect_error = [&](const std::string& json, const std::string& key) {
    std::ofstream(file) << json;
    try {
      load_flip_config(file);
      ADD_FAILURE() << "accepted: " << json;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("set_flip_bad.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_error(R"({"axis": 2})", "axis");
  nlohmann::json shipped;
  std::ifstream(project_root() / "configs/skills/backflip.json") >> shipped;
  nlohmann::json far = shipped;
  far["push_turn"] = 4.0;
  expect_error(far.dump(), "push_turn");
  nlohmann::json odd = shipped;
  odd["lead"]["torque"].erase(0);
  expect_error(odd.dump(), "torque");
  nlohmann::json fewer = shipped;
  for (int i = 0; i < 3; ++i) fewer["pivot"]["torque"].erase(0);
  expect_error(fewer.dump(), "knots");
  std::filesystem::remove(file);
}

}  // namespace set
