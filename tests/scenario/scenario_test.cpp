// The one scenario model: a file is checked once into typed requests, written back by to_json, and
// played headless by the player at tick boundaries in sim time; the shipped scenarios load.
#include "engine/scenario/scenario.h"

#include "common/paths.h"
#include "engine/robot/estimator_factory.h"
#include "engine/scenario/player.h"
#include "tests/live/video_support.h"

namespace set {
namespace {

using namespace set::video::test;

Scenario parse(const std::string& text, const std::string& source = "scenario") {
  return parse_scenario(nlohmann::json::parse(text), CommandRange{}, source);
}

TEST(Scenario, ReadsDurationRandomizationAndInitialState) {
  auto s = parse((R"({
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
  EXPECT_EQ(s.event_estimators(), std::vector<std::string>{"truth"});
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
      {R"({"seed": 1, "duration": 1, "foo": 1})", "foo: unknown field"},
      {R"({"seed": 1, "duration": 1, "events": [{"t": 1, "type": "teleport"}]})", "events[0].type: unknown event type"},
      {R"({"seed": 1, "duration": 1, "events": [{"t": 1, "type": "command", "vx": 9}]})",
       "events[0].vx: 9 is outside [-1, 2] m/s (in a command event)"},
      {R"({"seed": 1, "duration": 1, "events": [{"t": 1, "type": "push", "dv": 9}]})", "events[0].dv: 9 is outside"},
      {R"({"seed": 1, "duration": 1, "events": [{"t": 2, "type": "jump", "skill": "jump"},
                                               {"t": 1, "type": "jump", "skill": "jump"}]})",
       "events[1].t: 1 s is before the previous event's 2 s"},
      {R"({"seed": 1, "duration": 1, "events": [{"t": 1, "type": "jump", "skill": "jump", "height": 3}]})",
       "events[0].height"},
  };
  for (const auto& c : cases) {
    try {
      parse(c.json, "my.json");
      ADD_FAILURE() << c.json;
    } catch (const ScenarioError& e) {
      std::string m = e.what();
      EXPECT_EQ(m.rfind("my.json: ", 0), 0u) << m;
      EXPECT_NE(m.find(c.says), std::string::npos) << m;
    }
  }
}

TEST(Scenario, ToJsonReadsBackToTheSameScenario) {
  const Scenario s = parse(R"({
    "format": "set-inspector scenario 1", "name": "mix", "description": "every kind of event",
    "seed": 9, "duration": 4, "randomization": false, "initial": {"pose": "back", "state": "recover"},
    "estimator": "kf",
    "events": [{"t": 0.5, "type": "command", "vx": 0.6, "vy": -0.1, "yaw_rate": 0.2},
               {"t": 1.0, "type": "jump", "skill": "backflip", "height": 0.5},
               {"t": 1.5, "type": "push", "force": 20, "direction": [0, 3, 4], "duration": 0.2, "frame": "world"},
               {"t": 2.0, "type": "estimator", "name": "truth"}]})");
  ASSERT_EQ(s.events.size(), 4u);
  const auto& push = std::get<PushRequest>(s.events[2].request);
  EXPECT_EQ(push.kind, PushKind::Force);
  EXPECT_NEAR(push.direction[1], 0.6, 1e-12) << "the direction is normalized once, when read";
  const nlohmann::json written = to_json(s);
  EXPECT_EQ(to_json(parse_scenario(written, CommandRange{})), written);
  EXPECT_EQ(written["initial"]["pose"], "back");
  EXPECT_EQ(written["events"][1]["height"], 0.5);
  EXPECT_EQ(written["estimator"], "kf");
}

TEST(Scenario, ACommandMayCarryCmd3sHeightButASkillAimsAtItsOwn) {
  const Scenario s = parse(R"({"seed": 1, "duration": 2, "initial": {"state": "locomotion"},
    "events": [{"t": 0.1, "type": "command", "vx": 0.5, "height": 0.5},
               {"t": 0.2, "type": "command", "vx": 0.6}]})");
  const auto& with = std::get<CommandRequest>(s.events[0].request);
  ASSERT_TRUE(with.jump_height.has_value());
  EXPECT_EQ(*with.jump_height, 0.5);
  EXPECT_FALSE(std::get<CommandRequest>(s.events[1].request).jump_height.has_value());
  const nlohmann::json written = to_json(s);
  EXPECT_EQ(written["events"][0]["height"], 0.5);
  EXPECT_FALSE(written["events"][1].contains("height"));
  EXPECT_THROW(parse(R"({"seed": 1, "duration": 1,
    "events": [{"t": 0.1, "type": "command", "height": 9}]})"),
               ScenarioError);

  EngineConfig engine = load_engine_config(project_root());
  Episode episode(engine, policy_config_for(engine));
  add_estimators(episode, {"truth"}, project_root());
  episode.reset(1, InitialPose::Stand, StateId::Locomotion);
  EXPECT_EQ(apply(episode, s.events[0].request, {"truth"}).outcome, Outcome::Applied);
  EXPECT_EQ(episode.command().jump_height, 0.5);
  apply(episode, s.events[1].request, {"truth"});
  EXPECT_EQ(episode.command().vx, 0.6);
  EXPECT_EQ(episode.command().jump_height, 0.5) << "a command without a height keeps the one asked before";
  const Applied jump = apply(episode, SkillRequest{Skill::Jump, -1}, {"truth"});
  EXPECT_EQ(jump.outcome, Outcome::Applied) << jump.reason;
  const double own = episode.policy().default_height(Skill::Jump);
  EXPECT_EQ(std::get<SkillRequest>(jump.effective).height, own) << "the jump's default, not the command's 0.5";
  EXPECT_EQ(episode.command().jump_height, own) << "cmd[3] then carries the request's height";
}

TEST(Scenario, AnEventMayComeAfterThePreviousLandingAndReadsBackTheSame) {
  const Scenario s = parse(R"({"seed": 1, "duration": 9, "initial": {"state": "locomotion"},
    "events": [{"t": 0.5, "type": "jump", "skill": "jump"},
               {"after_landing": 1.5, "type": "jump", "skill": "backflip"},
               {"after_landing": 2, "type": "command", "vx": 0},
               {"t": 1.0, "type": "push", "dv": 0.3}]})");
  ASSERT_EQ(s.events.size(), 4u);
  EXPECT_FALSE(s.events[0].after_landing.has_value());
  ASSERT_TRUE(s.events[1].after_landing.has_value());
  EXPECT_EQ(*s.events[1].after_landing, 1.5);
  EXPECT_EQ(*s.events[2].after_landing, 2.0);
  EXPECT_EQ(s.skill_requests()[1].first, -1.0) << "its time is known only when it is played";
  const nlohmann::json written = to_json(s);
  EXPECT_EQ(written["events"][1]["after_landing"], 1.5);
  EXPECT_FALSE(written["events"][1].contains("t"));
  EXPECT_EQ(to_json(parse_scenario(written, CommandRange{})), written);
}

TEST(Scenario, BadAfterLandingTimingsNameTheEventAndWhy) {
  const std::string head = R"({"seed": 1, "duration": 5, "events": [{"t": 1, "type": "jump", "skill": "jump"}, )";
  const struct {
    std::string json;
    const char* says;
  } cases[] = {
      {R"({"seed": 1, "duration": 5, "events": [{"after_landing": 1, "type": "jump", "skill": "jump"}]})",
       "events[0].after_landing: no jump event before it"},
      {head + R"({"t": 2, "after_landing": 1, "type": "jump", "skill": "backflip"}]})", "not both"},
      {head + R"({"after_landing": -0.5, "type": "jump", "skill": "backflip"}]})",
       "events[1].after_landing: -0.5 s is outside [0, 600] s"},
      {head + R"({"after_landing": "soon", "type": "push", "dv": 0.3}]})", "events[1].after_landing: must be a number"},
      {head + R"({"type": "push", "dv": 0.3}]})", "events[1].t: missing"},
  };
  for (const auto& c : cases) {
    try {
      parse(c.json, "chain.json");
      ADD_FAILURE() << "no error for " << c.json;
    } catch (const ScenarioError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind("chain.json: ", 0), 0u) << m;
      EXPECT_NE(m.find(c.says), std::string::npos) << "'" << c.says << "' not in: " << m;
    }
  }
}

TEST(Scenario, AnAfterLandingEventComesThatLongAfterTheRobotIsBackInLocomotion) {
  auto script = parse(R"({"seed": 3, "duration": 8, "randomization": false, "initial": {"state": "locomotion"},
    "events": [{"t": 0.2, "type": "command", "vx": 0.6},
               {"t": 1.5, "type": "jump", "skill": "jump"},
               {"after_landing": 0.6, "type": "command", "vx": 0.3},
               {"t": 1.6, "type": "command", "vx": 0.9}]})");
  EngineConfig engine = load_engine_config(project_root());
  engine.randomization.enabled = false;
  Episode episode(engine, policy_config_for(engine));
  add_estimators(episode, {"truth"}, project_root());
  std::vector<double> applied;
  PlayOptions options;
  options.on_applied = [&](const Request&, const Applied&) { applied.push_back(episode.sim().time()); };
  ScenarioPlayer player(episode, script, {"truth"}, options);
  player.reset();
  const double dt = episode.policy().dt();
  double back_in_locomotion = -1;
  bool left = false;
  while (player.scenario_time() < 6.0 && applied.size() < 3) {
    player.apply_due();
    episode.tick();
    left |= episode.policy().state() == StateId::Skill;
    if (left && back_in_locomotion < 0 && episode.policy().state() == StateId::Locomotion)
      back_in_locomotion = player.scenario_time();
  }
  player.apply_due();
  ASSERT_GT(back_in_locomotion, 1.5) << "the jump ran and landed";
  ASSERT_EQ(applied.size(), 4u) << "the event timed by t after it waits for it, then comes at once";
  EXPECT_NEAR(applied[2] - player.start_time(), back_in_locomotion + 0.6, 1.5 * dt);
  EXPECT_EQ(applied[3], applied[2]);
  EXPECT_EQ(episode.command().vx, 0.9);
}

TEST(Scenario, AnAfterLandingEventAfterARefusedRequestCountsFromTheRefusal) {
  auto script = parse(R"({"seed": 3, "duration": 3, "initial": {"state": "stand_up"},
    "events": [{"t": 0.1, "type": "jump", "skill": "jump"},
               {"after_landing": 0.3, "type": "command", "vx": 0.4}]})");
  EngineConfig engine = load_engine_config(project_root());
  Episode episode(engine, policy_config_for(engine));
  add_estimators(episode, {"truth"}, project_root());
  ScenarioPlayer player(episode, script, {"truth"});
  player.reset();
  player.advance_to(0.38);
  ASSERT_EQ(player.refusals().size(), 1u) << "skills start from locomotion";
  EXPECT_EQ(episode.command().vx, 0.0);
  player.advance_to(0.41);
  EXPECT_EQ(episode.command().vx, 0.4);
}

TEST(Scenario, PlayerAppliesEventsAtTheirTimesOnTickBoundaries) {
  auto script = parse((R"({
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
  auto script = parse((R"({"seed": 1, "duration": 1, "estimator": "truth"})"));
  EngineConfig engine = load_engine_config(project_root());
  Episode episode(engine, policy_config_for(engine));
  add_estimators(episode, {"none"}, project_root());
  EXPECT_NO_THROW(ScenarioPlayer(episode, script, {"none"}));
}

TEST(Scenario, RefusedSkillRequestsAreReportedNotFatal) {
  // A jump while still standing up: the policy refuses it (skills start from locomotion).
  auto script = parse((R"({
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
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    ++files;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    Scenario s = read_scenario(entry.path(), CommandRange{});
    EXPECT_GE(s.duration, 5.0);
    // A skill that follows another comes 1.5-2.5 s after its landing.
    for (const auto& e : s.events)
      if (std::holds_alternative<SkillRequest>(e.request) && e.after_landing) {
        EXPECT_GE(*e.after_landing, 1.5);
        EXPECT_LE(*e.after_landing, 2.5);
      }
    EngineConfig engine = load_engine_config(project_root());
    Episode episode(engine, policy_config_for(engine));
    std::vector<std::string> names = {"truth"};
    for (const auto& n : s.event_estimators()) names.push_back(n);
    add_estimators(episode, names, project_root());
    EXPECT_NO_THROW(ScenarioPlayer(episode, s, names));
  }
  EXPECT_GE(files, 7) << "walk, jump, backflip, sideflip, reset, showcase, chain";
}

}  // namespace
}  // namespace set
