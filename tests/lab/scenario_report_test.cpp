// eval --scenario's report: the per-driver table, the skill requests' summary and the notes on
// trials that failed without a fall or saw an estimator go non-finite in shadow.
#include "engine/lab/evaluation/scenario_report.h"

#include <gtest/gtest.h>

namespace set {
namespace {

SkillOutcome outcome(const std::string& what, double apex_m, bool trunk_contact = false,
                     const std::string& skill = "jump", double flight_s = 0) {
  SkillOutcome o;
  o.outcome = what;
  o.skill = skill;
  o.apex_m = apex_m;
  o.trunk_contact = trunk_contact;
  o.flight_s = flight_s;
  return o;
}

TrialLog trial(const std::string& driver, int index, std::vector<SkillOutcome> outcomes) {
  TrialLog log;
  log.driver = driver;
  log.index = index;
  log.skill_outcomes = std::move(outcomes);
  return log;
}

TEST(ScenarioReport, TheSkillSummaryCountsOneDriversOutcomesEachSkillsApexFlightAndFalls) {
  std::vector<TrialLog> logs = {
      trial("set", 0, {outcome("success", 0.4, false, "jump", 0.3), outcome("not started", 0, false, "backflip")}),
      trial("set", 1,
            {outcome("no landing", 0.2, false, "jump"), outcome("body on the floor", 0.45, true, "backflip", 0.4),
             outcome("success", 0.5, false, "backflip", 0.2)}),
      trial("kf", 0, {outcome("success", 0.9)})};
  logs[1].fell = true;
  logs[1].stood_up = true;
  EXPECT_EQ(skill_request_summary("set", logs),
            "success 2, not started 1, no landing 1, body on the floor 1; jump: run 2, success 1, mean apex 0.300 m, "
            "mean flight 0.300 s (1 flew), body on the floor in 0; backflip: run 2, success 1, mean apex 0.475 m, "
            "mean flight 0.300 s (2 flew), body on the floor in 1; trials with a fall 1, stood up within 8 s 1");
  EXPECT_EQ(
      skill_request_summary("kf", logs),
      "success 1; jump: run 1, success 1, mean apex 0.900 m, mean flight 0.000 s (0 flew), body on the floor in 0");
  EXPECT_EQ(skill_request_summary("none", logs), "") << "a driver without trials has nothing to say";
}

TEST(ScenarioReport, ListsEveryDriverThenItsSkillsThenTheTrialsThatFailedOrFaulted) {
  ScenarioRunSpec spec;
  spec.policy_name = "model";
  spec.trials = 1;
  spec.seed = 7;
  spec.estimators = {"set", "kf"};
  RunResult set_run, kf_run;
  set_run.estimator = "set";
  set_run.attempts = 1;
  set_run.successes = 1;
  kf_run.estimator = "kf";
  kf_run.attempts = 1;
  std::vector<TrialLog> logs = {trial("set", 0, {outcome("success", 0.4)}), trial("kf", 0, {})};
  logs[1].failure = "off the ground at the end";
  EstimatorErrors faulted;
  faulted.name = "set";
  faulted.faulted_at = 1.5;
  logs[1].estimators.push_back(faulted);

  const std::string report = scenario_report("jump.json", spec, {set_run, kf_run}, logs);
  EXPECT_EQ(report.rfind("eval --scenario jump.json: policy model, 1 trials per driver, seed 7\n\n| driver |", 0), 0u)
      << report;
  const size_t set_row = report.find("| set | 0 | 0 | 1 / 1 |"), kf_row = report.find("| kf | 0 | 0 | 0 / 1 |");
  const size_t skills = report.find("\nskill requests, driver set: success 1; jump: run 1");
  const size_t failed = report.find("\nfailed: driver kf, trial 0: off the ground at the end");
  const size_t fault = report.find("\nestimator fault: set gave a non-finite estimate at 1.50 s (driver kf, trial 0)");
  ASSERT_NE(set_row, std::string::npos) << report;
  ASSERT_NE(kf_row, std::string::npos) << report;
  ASSERT_NE(skills, std::string::npos) << report;
  ASSERT_NE(failed, std::string::npos) << report;
  ASSERT_NE(fault, std::string::npos) << report;
  EXPECT_LT(set_row, kf_row);
  EXPECT_LT(kf_row, skills);
  EXPECT_LT(skills, failed);
  EXPECT_LT(failed, fault);
  EXPECT_EQ(report.find("driver kf: "), std::string::npos) << "kf's trials asked for no skill: no summary line";
  EXPECT_EQ(report.back(), '\n');
}

}  // namespace
}  // namespace set
