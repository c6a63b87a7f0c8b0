// What a person sees: a skill whose robot comes down on a body but the feet between take-off and
// landing has failed. Checked on a constructed robot kneeling on its calves (no trunk on the floor).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "engine/lab/evaluation/skill_trials.h"
#include "engine/lab/evaluation/trial_rules.h"
#include "tests/robot/test_support.h"

namespace set {
namespace {

// The robot put on the floor with its knees folded as far as they go, lowered until a body but
// the feet touches; nullopt if none does (the pose cannot be built).
std::optional<SimState> kneeling(Sim& sim) {
  sim.reset(1);
  SimState state = sim.save_state();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int knee = 3 * leg + 2;
    state.qpos[sim.index().qpos_adr[knee]] = sim.index().q_lo[knee] + 0.05;  // the knee's most folded end
  }
  for (double z = 0.30; z > 0.05; z -= 0.002) {
    state.qpos[2] = z;
    sim.restore(state);
    if (sim.non_foot_touches_floor()) return state;
  }
  return std::nullopt;
}

// The bodies (other than the world) whose geoms touch the floor now.
std::vector<int> bodies_on_floor(const Sim& sim) {
  std::vector<int> bodies;
  const mjData* d = sim.data();
  for (int i = 0; i < d->ncon; ++i) {
    const int f = sim.index().floor_geom, g1 = d->contact[i].geom1, g2 = d->contact[i].geom2;
    const int other = g1 == f ? g2 : g2 == f ? g1 : -1;
    if (other >= 0) bodies.push_back(sim.model()->geom_bodyid[other]);
  }
  return bodies;
}

TEST(TakeoffContact, StandingOnItsFeetIsNoBodyContactButKneelingOnItsCalvesIs) {
  Sim sim(test::nominal_config());
  sim.reset(1);
  EXPECT_FALSE(sim.non_foot_touches_floor()) << "on its four feet";
  const auto knelt = kneeling(sim);
  ASSERT_TRUE(knelt.has_value()) << "a knee reaches the floor before anything else but a foot";
  EXPECT_FALSE(sim.trunk_touches_floor()) << "the trunk alone would not count it";
  bool calf = false;
  for (int body : bodies_on_floor(sim))
    for (int foot : sim.index().foot_geom) calf |= body == sim.model()->geom_bodyid[foot];
  EXPECT_TRUE(calf) << "a calf (the body that carries a foot) is on the floor";
}

TEST(TakeoffContact, ACalfOnTheFloorBetweenTakeoffAndLandingFailsTheSkill) {
  Sim sim(test::nominal_config());
  const auto knelt = kneeling(sim);
  ASSERT_TRUE(knelt.has_value());
  sim.reset(1);
  const SimState standing = sim.save_state();

  TakeoffContactMeter before_takeoff;  // a flip's crouch and push may touch: no take-off yet
  sim.restore(*knelt);
  before_takeoff.update(sim, true, "crouch");
  before_takeoff.update(sim, true, "push");
  EXPECT_FALSE(before_takeoff.touched());

  TakeoffContactMeter in_flight;
  sim.restore(standing);
  in_flight.update(sim, true, "flight");
  sim.restore(*knelt);
  in_flight.update(sim, true, "flight");
  EXPECT_TRUE(in_flight.touched());

  TakeoffContactMeter on_landing;  // the land phase counts too, up to the hand-back to Locomotion
  sim.restore(standing);
  on_landing.update(sim, true, "flight");
  on_landing.update(sim, true, "land");
  sim.restore(*knelt);
  on_landing.update(sim, true, "land");
  EXPECT_TRUE(on_landing.touched());

  TakeoffContactMeter after_landing;  // back in Locomotion: its steps are no longer the skill's
  sim.restore(standing);
  after_landing.update(sim, true, "flight");
  after_landing.update(sim, false, "");
  sim.restore(*knelt);
  after_landing.update(sim, false, "");
  after_landing.update(sim, true, "flight");  // a later skill's flight is not this one's
  EXPECT_FALSE(after_landing.touched());

  const SkillSuccessRule& rule = trial_rules(project_root()).skill_success;
  EXPECT_STREQ(skill_verdict(rule, Skill::Backflip, true, 2 * M_PI, 0.0, in_flight.touched()), "body on the floor");
  EXPECT_STREQ(skill_verdict(rule, Skill::Backflip, true, 2 * M_PI, 0.0, before_takeoff.touched()), "success");
}

}  // namespace
}  // namespace set
