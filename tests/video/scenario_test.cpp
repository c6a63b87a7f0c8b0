// Scenario files played headless: the session's parser checks the events, the player applies them
// at tick boundaries in sim time; the shipped scenarios load.
#include "engine/video/scenario_script.h"

#include "common/paths.h"
#include "engine/estimator_factory.h"
#include "tests/video/video_support.h"

namespace set::video {
namespace {

using namespace set::video::test;

TEST(Scenario, ReadsDurationRandomizationAndInitialState) {
  auto s = scenario_from_json(nlohmann::json::parse(R"({
    "seed": 4, "duration": 3.5, "randomization": false,
    "initial": {"pose": "side", "state": "recover"}, "estimator": "kf",
    "events": [{"t": 1, "type": "estimator", "name": "truth"}, {"t": 2, "type": "estimator", "name": "truth"}]})"));
  EXPECT_EQ(s.seed, 4u);
  EXPECT_DOUBLE_EQ(s.duration, 3.5);
  ASSERT_TRUE(s.randomization.has_value());
  EXPECT_FALSE(*s.randomization);
  EXPECT_EQ(s.pose, InitialPose::Side);
  EXPECT_EQ(s.start, StateId::Recover);
  EXPECT_EQ(s.estimator, "kf");
  EXPECT_EQ(s.event_estimators, std::vector<std::string>{"truth"});
}

TEST(Scenario, NamesTheFileAndKeyOfEveryMistake) {
  const struct {
    const char* json;
    const char* says;
  } cases[] = {
      {R"({"duration": 1})", "seed"},
      {R"({"seed": 1})", "duration: missing"},
      {R"({"seed": 1, "duration": "long"})", "duration: must be a number"},
      {R"({"seed": 1, "duration": 0})", "duration"},
      {R"({"seed": 1, "duration": 1, "randomization": "yes"})", "randomization"},
      {R"({"seed": 1, "duration": 1, "initial": {"pose": "flying"}})", "initial.pose"},
      {R"({"seed": 1, "duration": 1, "initial": {"state": "dancing"}})", "initial.state"},
      {R"({"seed": 1, "duration": 1, "initial": {"speed": 1}})", "initial.speed"},
      {R"([1, 2])", "object"},
  };
  for (const auto& c : cases) {
    try {
      scenario_from_json(nlohmann::json::parse(c.json), "my.json");
      ADD_FAILURE() << c.json;
    } catch (const ScenarioError& e) {
      std::string m = e.what();
      EXPECT_EQ(m.rfind("my.json: ", 0), 0u) << m;
      EXPECT_NE(m.find(c.says), std::string::npos) << m;
    }
  }
}

TEST(Scenario, PlayerAppliesEventsAtTheirTimesOnTickBoundaries) {
  auto script = scenario_from_json(nlohmann::json::parse(R"({
    "seed": 2, "duration": 2, "randomization": false, "initial": {"state": "locomotion"},
    "events": [{"t": 0.5, "type": "command", "vx": 0.6},
               {"t": 0.8, "type": "push", "dv": 0.5, "direction": "left"},
               {"t": 1.0, "type": "estimator", "name": "none"},
               {"t": 1.2, "type": "command", "vx": 1.5, "yaw_rate": 2}]})"));
  EngineConfig engine = load_engine_config(project_root());
  engine.randomization.enabled = false;
  Episode episode(engine, policy_config_for(engine));
  add_estimators(episode, {"truth", "none"}, project_root());
  ScenarioPlayer player(episode, script, {"truth", "none"});
  player.reset();
  EXPECT_NEAR(player.scenario_time(), 0.0, 1e-12);
  player.advance_to(0.498);
  EXPECT_EQ(episode.command().vx, 0.0);
  player.advance_to(0.5);
  EXPECT_EQ(episode.command().vx, 0.6);
  EXPECT_NE(player.last_event().find("command vx 0.60"), std::string::npos) << player.last_event();
  player.advance_to(0.9);
  EXPECT_NE(player.last_event().find("push 0.5 m/s left"), std::string::npos) << player.last_event();
  EXPECT_EQ(episode.driver(), 0);
  player.advance_to(1.0);
  EXPECT_EQ(episode.driver(), 1);
  player.advance_to(1.3);
  EXPECT_LT(episode.command().yaw_rate, 1.5) << "clamped into the command envelope (|vx * yaw| <= 1.5 m/s^2)";
  EXPECT_FALSE(player.refusals().empty()) << "the clamp is reported";
}

TEST(Scenario, TheScenariosOwnEstimatorIsOnlyADefault) {
  // Recorded with another driver: the scenario's "estimator" need not be loaded.
  auto script = scenario_from_json(nlohmann::json::parse(R"({"seed": 1, "duration": 1, "estimator": "truth"})"));
  EngineConfig engine = load_engine_config(project_root());
  Episode episode(engine, policy_config_for(engine));
  add_estimators(episode, {"none"}, project_root());
  EXPECT_NO_THROW(ScenarioPlayer(episode, script, {"none"}));
}

TEST(Scenario, RefusedSkillRequestsAreReportedNotFatal) {
  // A jump while still standing up: the policy refuses it (skills start from locomotion).
  auto script = scenario_from_json(nlohmann::json::parse(R"({
    "seed": 2, "duration": 1, "initial": {"state": "stand_up"},
    "events": [{"t": 0.1, "type": "jump", "skill": "jump", "height": 0.35}]})"));
  EngineConfig engine = load_engine_config(project_root());
  Episode episode(engine, policy_config_for(engine));
  add_estimators(episode, {"truth"}, project_root());
  ScenarioPlayer player(episode, script, {"truth"});
  player.reset();
  player.advance_to(0.2);
  ASSERT_EQ(player.refusals().size(), 1u);
  EXPECT_NE(player.refusals()[0].find("jump"), std::string::npos) << player.refusals()[0];
  EXPECT_NE(player.last_event().find("refused"), std::string::npos);
}

TEST(Scenario, ShippedScenariosLoadAndTheirEventsCheck) {
  const fs::path dir = project_root() / "configs" / "scenarios";
  for (const char* name : {"walk.json", "jump.json", "showcase.json"}) {
    SCOPED_TRACE(name);
    ScenarioScript s = read_scenario(dir / name);
    EXPECT_GE(s.duration, 5.0);
    EngineConfig engine = load_engine_config(project_root());
    Episode episode(engine, policy_config_for(engine));
    std::vector<std::string> names = {"truth"};
    for (const auto& n : s.event_estimators) names.push_back(n);
    add_estimators(episode, names, project_root());
    EXPECT_NO_THROW(ScenarioPlayer(episode, s, names));
  }
}

}  // namespace
}  // namespace set::video
