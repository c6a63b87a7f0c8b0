// The worked examples of docs/extending.md, registered from this folder's files alone: the leg
// odometry estimator (leg_odometry_estimator.cpp) is listed, made by name, scored by eval in
// shadow and driving, planned by the paper suite as a row of its tables, and offered by serve.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "app/commands.h"
#include "common/paths.h"
#include "engine/lab/evaluation/paper_plan.h"
#include "engine/lab/evaluation/paper_suite.h"
#include "engine/lab/evaluation/scenario_run.h"
#include "engine/robot/estimator_factory.h"
#include "estimator/registry/registry.h"
#include "tests/lab/eval_support.h"

namespace set {
namespace {

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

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
  const PaperPlan plan = plan_paper_suite(project_root(), paper_config(project_root()), 1, 1, {});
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

}  // namespace
}  // namespace set
