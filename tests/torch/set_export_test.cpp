// The shipped SET exported as TorchScript by examples/pytorch/export_set.py (tests/estimator/
// torch_reference.py's model, Debian's python3-torch) runs in the loop beside the C++ SET: on every
// tick of a walk episode (each feeding back its own outputs where its config has feedback) they
// agree within 1e-5.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "engine/lab/evaluation/paper_plan.h"
#include "engine/lab/evaluation/paper_suite.h"
#include "engine/lab/evaluation/scenario_run.h"
#include "estimator/torch/torch_estimator.h"
#include "tests/lab/eval_support.h"

namespace set {
namespace {

// The shipped set-all exported into dir (examples/pytorch/export_set.py), the torch kind registered.
std::filesystem::path exported_set_all(const std::filesystem::path& dir) {
  const auto module = dir / "set-all.pt";
  const std::string run = "/usr/bin/python3 " + (project_root() / "examples/pytorch/export_set.py").string() + " " +
                          (project_root() / "assets/weights/set-all.safetensors").string() + " " + module.string() +
                          " > /dev/null";
  EXPECT_EQ(std::system(run.c_str()), 0) << run;
  register_torch_estimator_kind();
  return module;
}

TEST(TorchSetExport, TheTorchScriptSetAgreesWithTheCppSetOnEveryTick) {
  const eval_test::TempDir dir;
  const auto module = exported_set_all(dir.path);
  const std::string torch_name = "torch:" + module.string();
  const ScenarioRunSpec spec = eval_test::spec_for("walk", {"truth", "set:all", torch_name}, "truth");
  Trace trace;
  const TrialLog log = run_scenario_trial(spec, trial_scenarios(spec)[0], 0, &trace);
  ASSERT_FALSE(log.fell);
  ASSERT_GE(trace.time.back(), 10.0);
  double largest = 0;
  int worst = -1;
  for (size_t t = 0; t < trace.estimates.size(); ++t)
    for (int k = 0; k < 4; ++k) {
      const double d = std::abs(trace.estimates[t][1][k] - trace.estimates[t][2][k]);
      if (d > largest) largest = d, worst = static_cast<int>(t);
    }
  EXPECT_LE(largest, 1e-5) << "at tick " << worst << " of " << trace.estimates.size();
  EXPECT_GT(trace.estimates.size(), 500u);  // 50 Hz over the whole episode
}

// A module given to the paper suite (eval --suite paper --estimators torch:...) is a row of Tables
// I and III (driving the walk, the stress runs and the reset) and a shadow of Table II.
TEST(TorchSetExport, AModuleIsARowOfThePaperSuite) {
  const eval_test::TempDir dir;
  const auto module = exported_set_all(dir.path);
  const std::string name = "torch:" + module.string();
  const PaperPlan plan = plan_paper_suite(project_root(), paper_config(project_root()), 1, 1, {}, {name});
  ASSERT_GE(plan.drivers.size(), 3u);
  EXPECT_EQ(plan.drivers[plan.drivers.size() - 3].kind, name);  // before w/o Estimator and Ground-true
  EXPECT_EQ(plan.resolved.at(name), name);
  int driving = 0, shadowing = 0;
  for (const auto& p : plan.runs) {
    ASSERT_TRUE(p.unavailable.empty() || p.spec.driver != name) << p.unavailable;
    driving += p.spec.driver == name;
    shadowing += p.spec.driver == "truth" && p.spec.condition == "nominal" &&
                 std::count(p.spec.estimators.begin(), p.spec.estimators.end(), name) == 1;
  }
  EXPECT_EQ(driving, 1 + 3 + 1);   // the walk (Table I), three skills under stress and the reset (Table III)
  EXPECT_GE(shadowing, 1 + 3);     // the truth-driven walk and Table II's three tasks
}

}  // namespace
}  // namespace set
