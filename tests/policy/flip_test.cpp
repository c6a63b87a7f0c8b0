// The flip skill's machinery (engine/policy/flip.*). No flip config ships yet (it does not
// complete a full turn at 12 N·m: see the README, "Policy II"), so these tests build the config
// in code and check what the skill does do: it slows the trot to its approach speed, runs its
// phases in order, turns the trunk the configured way while pushing, and holds off the reset
// trigger while it pushes.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "common/paths.h"
#include "engine/episode.h"
#include "engine/policy/flip_config.h"

namespace set {

namespace {
FlipConfig pushing_backflip() {
  FlipConfig c;
  c.axis = 1;
  c.direction = -1;
  c.crouch_height = 0.17, c.crouch_time = 0.15, c.crouch_tilt = 0.2;
  c.rotate_accel = 10, c.spin_accel_max = 150, c.lead_release = 1.2;
  c.push_accel_max = 20, c.launch_spin = 0.3;
  return c;
}
}  // namespace

TEST(Flip, IsAvailableOnlyWithItsConfigAndRefusedWithTheFileNamedOtherwise) {
  EngineConfig engine = load_engine_config(project_root());
  PolicyConfig policy = policy_config_for(engine);
  policy.backflip.reset();
  Policy without(policy);
  EXPECT_FALSE(without.skill_available(Skill::Backflip));
  EXPECT_NE(without.request_skill(Skill::Backflip, 0.45).find("configs/skills/backflip.json"), std::string::npos);
  policy.backflip = pushing_backflip();
  Policy with(policy);
  EXPECT_TRUE(with.skill_available(Skill::Backflip));
  EXPECT_EQ(with.height_range(Skill::Backflip), policy.backflip->height_range);
}

TEST(Flip, SlowsToItsApproachSpeedRunsItsPhasesInOrderAndTurnsBackwards) {
  EngineConfig engine = load_engine_config(project_root());
  PolicyConfig policy = policy_config_for(engine);
  policy.backflip = pushing_backflip();
  Episode episode(engine, policy);
  episode.add_builtin_estimator("truth");
  episode.reset(3);
  Command c;
  c.vx = 1.2;
  c.jump_height = 0.45;
  episode.set_command(c);
  const Sim& sim = episode.sim();
  while (sim.time() < 2.5) episode.tick();
  ASSERT_EQ(episode.request_skill(Skill::Backflip), "");
  std::vector<std::string> phases;
  double speed_at_start = -1, pitch_rate_min = 0;
  int triggers_while_pushing = 0;
  while (sim.time() < 6.0) {
    episode.tick();
    if (episode.policy().state() != StateId::Skill) {
      if (!phases.empty()) break;
      continue;
    }
    std::string phase = episode.policy().skill_phase();
    if (phases.empty()) speed_at_start = sim.truth().vx;
    if (phases.empty() || phases.back() != phase) phases.push_back(phase);
    if (phase == "rotate" || phase == "launch") {
      pitch_rate_min = std::min(pitch_rate_min, sim.data()->qvel[4]);  // trunk y rate, body frame
      triggers_while_pushing += episode.policy().reset_triggered_this_tick();
    }
  }
  const std::vector<std::string> expected{"step", "crouch", "rotate", "launch", "flight"};
  ASSERT_GE(phases.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(phases[i], expected[i]);
  EXPECT_LT(speed_at_start, policy.backflip->approach_speed + 0.25);
  EXPECT_LT(pitch_rate_min, -4.0);  // nose up: a backward turn
  EXPECT_EQ(triggers_while_pushing, 0);
}

TEST(Flip, ConfigErrorsNameTheFileAndTheKey) {
  const auto file = std::filesystem::temp_directory_path() / "set_flip_bad_axis.json";
  std::ofstream(file) << R"({"axis": 2})";
  try {
    load_flip_config(file);
    FAIL() << "axis 2 was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("set_flip_bad_axis.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("axis"), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
}

}  // namespace set
