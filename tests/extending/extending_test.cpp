// The worked examples of docs/extending.md, registered from this folder's files alone: the leg
// odometry estimator (leg_odometry_estimator.cpp) is listed, made by name, scored by eval in
// shadow and driving, planned by the paper suite as a row of its tables, and offered by serve; the
// hop (hop_skill.cpp) is loaded from its config, offered by the policy, run by eval's trials,
// planned by the paper suite and shown by serve's /api/state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "app/commands.h"
#include "common/paths.h"
#include "engine/lab/evaluation/paper_plan.h"
#include "engine/lab/evaluation/paper_suite.h"
#include "engine/lab/evaluation/scenario_run.h"
#include "engine/policy/policy.h"
#include "engine/robot/estimator_factory.h"
#include "estimator/registry/registry.h"
#include "tests/extending/hop_skill.h"
#include "tests/lab/eval_support.h"
#include "tests/web/live_server.h"

namespace set {
namespace {

namespace fs = std::filesystem;

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

// A project root with the shipped assets and configs plus the hop's config and scenario.
struct RootWithHop {
  eval_test::TempDir dir;
  RootWithHop() {
    const fs::path shipped = project_root();
    fs::create_directory_symlink(shipped / "assets", dir.path / "assets");
    // configs/ and its skills/ and scenarios/ as real folders (the hop's files go there), every
    // other entry a link to the shipped one.
    const std::vector<fs::path> folders = {"configs", "configs/skills", "configs/scenarios"};
    for (const auto& folder : folders) {
      fs::create_directories(dir.path / folder);
      for (const auto& e : fs::directory_iterator(shipped / folder))
        if (std::find(folders.begin(), folders.end(), folder / e.path().filename()) == folders.end())
          fs::create_symlink(e.path(), dir.path / folder / e.path().filename());
    }
    fs::copy_file(shipped / "tests/extending/hop.json", dir.path / "configs/skills/hop.json");
    std::ofstream(dir.path / "configs/scenarios/hop.json") << R"({"format": "set-inspector scenario 1", "name": "hop",
      "description": "Trot, hop twice, stop.", "seed": 5, "duration": 10.0, "randomization": true,
      "initial": {"pose": "stand", "state": "stand_up"}, "estimator": "truth", "events": [
        {"t": 1.5, "type": "command", "vx": 0.3},
        {"t": {"uniform": [3.0, 3.5]}, "type": "jump", "skill": "hop", "height": 0.3},
        {"t": {"uniform": [5.5, 6.0]}, "type": "jump", "skill": "hop", "height": 0.3},
        {"t": 7.5, "type": "command", "vx": 0.0}]})";
  }
  const fs::path& path() const { return dir.path; }
};

TEST(Extending, ARegisteredEstimatorIsListedAndMadeByName) {
  const EstimatorKind* kind = find_estimator_kind("legodo");
  ASSERT_NE(kind, nullptr);
  EXPECT_TRUE(kind->registered);
  EXPECT_EQ(estimator_kinds().back(), "legodo");  // after the built-ins
  EXPECT_TRUE(contains(available_estimators(project_root()), "legodo"));
  MadeEstimator made = make_estimator("legodo", project_root());
  ASSERT_NE(made.estimator, nullptr);
  EXPECT_EQ(made.estimator->name(), "legodo");
  EXPECT_THROW(parse_estimator_name("legodo:walk"), EstimatorError);  // no weight variants
}

TEST(Extending, EvalScoresTheNewEstimatorInShadowAndDriving) {
  for (const std::string driver : {"truth", "legodo"}) {
    ScenarioRunSpec spec = eval_test::spec_for("walk", {"truth", "none", "legodo"}, driver);
    const std::vector<TrialLog> logs = run_scenario_trials(spec, 1);
    ASSERT_EQ(logs.size(), 1u);
    const auto& estimators = logs[0].estimators;
    ASSERT_EQ(estimators.size(), 3u);
    EXPECT_EQ(estimators[2].name, "legodo");
    EXPECT_GT(estimators[2].whole.ticks, 100) << driver;
    for (int k = 0; k < 4; ++k) EXPECT_TRUE(std::isfinite(estimators[2].whole.rmse()[k])) << driver << " " << k;
    if (driver == "truth") {
      // Leg odometry sees the body's height from its feet; `none` assumes the nominal stand.
      EXPECT_LT(estimators[2].whole.rmse()[0], 0.05);
    }
  }
}

TEST(Extending, ThePaperSuitePlansTheNewEstimatorAsARowOfItsTables) {
  const std::vector<DriverRow> rows = paper_drivers();
  auto row = std::find_if(rows.begin(), rows.end(), [](const DriverRow& r) { return r.kind == "legodo"; });
  ASSERT_NE(row, rows.end());
  EXPECT_EQ(row->label, "Leg odometry");
  EXPECT_EQ(rows.back().kind, "truth");  // the reference rows stay last
  const RootWithHop root;                // this program also registers the hop: the suite plans its scenario too
  const PaperPlan plan = plan_paper_suite(root.path(), paper_config(root.path()), 1, 1, {});
  int driven = 0, shadowed = 0;
  for (const auto& run : plan.runs) {
    driven += run.spec.driver == "legodo";
    shadowed += run.spec.driver == "truth" && contains(run.spec.estimators, "legodo");
  }
  EXPECT_GE(driven, 5);    // Table I walking, Table III's three tasks and the reset
  EXPECT_GE(shadowed, 4);  // Table I's truth run and Table II's three tasks
}

TEST(Extending, ServeRunsTheNewEstimatorByDefault) {
  std::string serve_default;
  for (const auto& command : app::all_commands())
    for (const auto& flag : command.flags)
      if (command.name == "serve" && flag.name == "estimators") serve_default = flag.default_value;
  EXPECT_EQ(serve_default, "truth,none,kf,legodo,set,set-tf,mlp");
}

TEST(Extending, ARegisteredSkillIsInTheTableAndLoadedFromItsConfig) {
  const Skill hop = example::hop_skill();
  EXPECT_EQ(skill_from_name("hop"), hop);
  EXPECT_EQ(skill_names().back(), "hop");
  EXPECT_FALSE(is_flip(hop));
  EXPECT_EQ(skill_entry(hop).label, "Hop");
  EXPECT_FALSE(Policy(load_policy_config(project_root())).skill_available(hop));  // no configs/skills/hop.json
  const RootWithHop root;
  const Policy policy(load_policy_config(root.path()));
  ASSERT_TRUE(policy.skill_available(hop));
  EXPECT_EQ(policy.height_range(hop), (std::array<double, 2>{0.25, 0.35}));
  EXPECT_TRUE(policy.skill_available(Skill::Backflip)) << "the built-ins load as before";
}

TEST(Extending, RegisteringASkillRefusesATakenNameOrKeyAndAnEntryWithoutItsParts) {
  example::hop_skill();
  auto refused = [](SkillEntry e) {
    try {
      register_skill(std::move(e));
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  auto entry = [](std::string name, std::string key) {
    SkillEntry e = skill_entry(example::hop_skill());
    e.name = std::move(name), e.key = std::move(key), e.label = "Other";
    return e;
  };
  EXPECT_EQ(refused(entry("backflip", "x")), "register_skill 'backflip': name: taken");
  EXPECT_EQ(refused(entry("hop", "x")), "register_skill 'hop': name: taken");
  EXPECT_EQ(refused(entry("skip", "j")), "register_skill 'skip': key: 'j' is jump's");
  EXPECT_EQ(refused(entry("skip", "J")), "register_skill 'skip': key: must be one lower-case letter");
  EXPECT_EQ(refused(entry("none", "x")), "register_skill 'none': name: must be a name other than '' and 'none'");
  SkillEntry no_state = entry("skip", "x");
  no_state.make_state = nullptr;
  EXPECT_EQ(refused(no_state), "register_skill 'skip': make_state: missing");
  EXPECT_EQ(skill_from_name("skip"), std::nullopt);
}

TEST(Extending, EvalRunsTheHopInItsScenarioAndItLands) {
  const RootWithHop root;
  ScenarioRunSpec spec = eval_test::spec_for("walk", {"truth", "legodo"}, "truth", 6);
  spec.engine = load_engine_config(root.path());
  spec.policy = policy_config_for(spec.engine);
  spec.task = "hop";
  spec.source = (root.path() / "configs/scenarios/hop.json").string();
  spec.scenario = read_scenario_json(root.path() / "configs/scenarios/hop.json");
  const double h_walk = spec.policy.stand.h_walk;
  for (const TrialLog& log : run_scenario_trials(spec, 2)) {
    EXPECT_FALSE(log.fell);
    ASSERT_EQ(log.skill_outcomes.size(), 2u);
    for (const auto& o : log.skill_outcomes) {
      EXPECT_EQ(o.outcome, "success") << "trial " << log.index << " at " << o.requested_at;
      EXPECT_GT(o.apex_m, h_walk + 0.03) << "trial " << log.index << ": a hop rises above the stand";
    }
  }
}

TEST(Extending, ThePaperSuitePlansTheHopBesideTheBuiltInSkills) {
  const RootWithHop root;
  const PaperPlan plan = plan_paper_suite(root.path(), paper_config(root.path()), 1, 1, {});
  int hop_runs = 0;
  for (const auto& run : plan.runs)
    if (run.spec.task == "hop") hop_runs += run.unavailable.empty();
  EXPECT_GE(hop_runs, 2);  // Table II's truth-driven run and Table III's stress runs
}

TEST(Extending, ServeShowsTheNewSkillAndEstimatorKindInItsState) {
  web::test::Live live(true, 16, {}, [](session::SessionOptions&, PolicyConfig& policy) {
    policy.skill_configs["hop"] = example::load_hop_config(project_root() / "tests/extending/hop.json");
  });
  const nlohmann::json state = live.wait_state();
  bool hop = false, legodo = false;
  for (const auto& s : state["skill_table"])
    hop |= s["name"] == "hop" && s["label"] == "Hop" && s["key"] == "h" && s["available"] == true;
  for (const auto& k : state["estimator_kinds"]) legodo |= k["name"] == "legodo";
  EXPECT_TRUE(hop) << state["skill_table"].dump();
  EXPECT_TRUE(legodo);
}

}  // namespace
}  // namespace set
