// Scenario templates: ranges drawn per trial from the seed, and bad files named by file, event and
// field (docs/scenarios.md, "Templates").
#include "engine/scenario/scenario_template.h"

#include "engine/lab/evaluation/scenario_run.h"
#include "tests/lab/eval_support.h"

namespace set {
namespace {

using namespace set::eval_test;
using nlohmann::json;

const json kTemplate = json::parse(R"({
  "seed": 5, "duration": 4,
  "events": [{"t": 1.0, "type": "command", "vx": {"uniform": [0.2, 0.8]}, "vy": {"choice": [-0.3, 0.3]}},
             {"t": {"uniform": [2.0, 2.5]}, "type": "push", "dv": 0.4, "direction": {"choice": ["left", "right"]}}]})");

TEST(ScenarioTemplate, DrawsEveryRangeWithinItsBoundsAndTheSameForTheSameSeed) {
  std::set<double> vx_seen;
  for (uint64_t seed = 0; seed < 50; ++seed) {
    json a = draw_scenario_values(kTemplate, seed), b = draw_scenario_values(kTemplate, seed);
    EXPECT_EQ(a, b);
    EXPECT_FALSE(has_drawn_values(a));
    const double vx = a["events"][0]["vx"], vy = a["events"][0]["vy"], t = a["events"][1]["t"];
    EXPECT_GE(vx, 0.2);
    EXPECT_LE(vx, 0.8);
    EXPECT_TRUE(vy == -0.3 || vy == 0.3) << vy;
    EXPECT_GE(t, 2.0);
    EXPECT_LE(t, 2.5);
    const std::string d = a["events"][1]["direction"];
    EXPECT_TRUE(d == "left" || d == "right") << d;
    vx_seen.insert(vx);
    EXPECT_EQ(a["seed"], 5) << "the seed is never drawn";
  }
  EXPECT_GT(vx_seen.size(), 40u) << "different seeds draw different values";
}

TEST(ScenarioTemplate, EveryTrialOfARunIsItsOwnEpisodeAndTheSameForEveryDriver) {
  const CommandRange range;
  auto a = trial_scenario(kTemplate, "t.json", range, 7, 0), b = trial_scenario(kTemplate, "t.json", range, 7, 0);
  auto c = trial_scenario(kTemplate, "t.json", range, 7, 1), d = trial_scenario(kTemplate, "t.json", range, 8, 0);
  EXPECT_EQ(to_json(a), to_json(b));
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_NE(a.seed, c.seed);
  EXPECT_NE(to_json(a)["events"], to_json(c)["events"]);
  EXPECT_NE(a.seed, d.seed);
}

TEST(ScenarioTemplate, AFixedRunDrawsFromTheScenariosOwnSeed) {
  auto a = parse_scenario(kTemplate, CommandRange{}, "t.json"), b = parse_scenario(kTemplate, CommandRange{}, "t.json");
  EXPECT_EQ(to_json(a), to_json(b));
  EXPECT_FALSE(has_drawn_values(to_json(a)));
  EXPECT_EQ(a.seed, 5u);
}

// A bad file must fail with "<file>: events[k].<field>: ... (in a <type> event)" before any trial runs.
void expect_error(const std::string& text, const std::vector<std::string>& says) {
  TempDir dir;
  const fs::path file = dir.write("bad.json", text);
  ScenarioRunSpec spec = spec_for("walk", {"truth"}, "truth", 3);
  spec.source = file.string();
  try {
    spec.scenario = read_scenario_json(file);
    trial_scenarios(spec);
    ADD_FAILURE() << "no error for " << text;
  } catch (const ScenarioError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(file.string() + ": ", 0), 0u) << m;
    for (const auto& s : says) EXPECT_NE(m.find(s), std::string::npos) << "'" << s << "' not in: " << m;
  }
}

TEST(ScenarioTemplate, BadScenarioFilesNameTheFileTheEventAndTheField) {
  const std::string head = R"({"seed": 1, "duration": 5, "events": [{"t": 1, "type": "command", "vx": 0.5}, )";
  expect_error(head + R"({"t": 2, "type": "flip", "height": 0.3}]})", {"events[1].type", "unknown event type 'flip'"});
  expect_error(head + R"({"t": 0.5, "type": "push", "dv": 0.3}]})", {"events[1].t: 0.5", "time order", "(in a push event)"});
  expect_error(head + R"({"t": 2, "type": "push", "dv": 7}]})", {"events[1].dv", "(in a push event)"});
  expect_error(head + R"({"t": 2, "type": "command", "vx": "fast"}]})", {"events[1].vx", "(in a command event)"});
  expect_error(head + R"({"t": 2, "type": "jump", "skill": "jump", "height": 3}]})", {"events[1].height", "(in a jump event)"});
  expect_error(head + R"({"t": 2, "type": "push", "dv": {"uniform": [0.5, 0.1]}}]})",
               {"events[1].dv: uniform", "lo <= hi", "(in a push event)"});
  expect_error(head + R"({"t": 2, "type": "push", "dv": {"choice": []}}]})", {"events[1].dv: choice", "(in a push event)"});
  expect_error(head + R"({"t": 2, "type": "push", "dv": 0.3, "colour": "red"}]})", {"events[1].colour", "(in a push event)"});
  expect_error(head + R"({"type": "push", "dv": 0.3}]})", {"events[1].t: missing", "(in a push event)"});
  expect_error(R"({"seed": {"uniform": [1, 5]}, "duration": 5, "events": []})", {"seed", "cannot be a range"});
  expect_error(R"({"seed": 1, "duration": 5, "events": [{"t": 1, "type": "estimator", "name": "kf"}]})",
               {"estimator events"});
  // Drawn values are checked too: a range reaching past a limit fails on the trial that draws there.
  expect_error(head + R"({"t": 2, "type": "push", "dv": {"uniform": [2.5, 9]}}]})", {"events[1].dv", "(in a push event)"});
}

TEST(ScenarioTemplate, RecordsReaderNamesTheEventOfAnUnknownTypeOrATimeOutOfOrder) {
  for (const auto& [text, says] : std::vector<std::pair<std::string, std::string>>{
           {R"({"seed": 1, "duration": 5, "events": [{"t": 1, "type": "dance"}]})", "events[0].type: unknown event type 'dance'"},
           {R"({"seed": 1, "duration": 5, "events": [{"t": 3, "type": "command"}, {"t": 1, "type": "command"}]})",
            "events[1].t: 1 s is before"}}) {
    try {
      parse_scenario(json::parse(text), CommandRange{}, "rec.json");
      ADD_FAILURE() << text;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("rec.json: " + says), std::string::npos) << e.what();
    }
  }
}

// Each flip template against a policy that has the flip and one that lacks it, whichever flip
// configs ship (a stand-in plan gives the policy a sideflip: only its presence is checked here).
TEST(ScenarioTemplate, ShippedTemplatesDrawValidTrialsWhenThePolicyHasTheSkill) {
  for (const std::string task : {"walk", "jump", "backflip", "sideflip", "reset"}) {
    SCOPED_TRACE(task);
    ScenarioRunSpec spec = spec_for(task, {"truth"}, "truth", 20);
    EXPECT_TRUE(has_drawn_values(spec.scenario)) << "a template draws something per trial";
    FlipConfig sideflip;
    sideflip.axis = 0;
    spec.policy.backflip = load_flip_config(project_root() / "configs/skills/backflip.json");
    spec.policy.sideflip = sideflip;
    EXPECT_EQ(trial_scenarios(spec).size(), 20u);
  }
}

TEST(ScenarioTemplate, FlipTemplatesSayTheSkillIsNotAvailableWhenThePolicyLacksIt) {
  for (const std::string task : {"backflip", "sideflip"}) {
    SCOPED_TRACE(task);
    ScenarioRunSpec spec = spec_for(task, {"truth"}, "truth", 20);
    spec.policy.backflip.reset();
    spec.policy.sideflip.reset();
    try {
      trial_scenarios(spec);
      ADD_FAILURE() << "the policy has no " << task << " skill, yet the template was accepted";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("'" + task + "' is not available"), std::string::npos) << e.what();
    }
  }
  ScenarioRunSpec jump = spec_for("jump", {"truth"}, "truth", 20);  // the other templates need no flip
  jump.policy.backflip.reset();
  jump.policy.sideflip.reset();
  EXPECT_EQ(trial_scenarios(jump).size(), 20u);
}

}  // namespace
}  // namespace set
