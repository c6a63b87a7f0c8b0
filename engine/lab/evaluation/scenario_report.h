#pragma once
// eval --scenario's report on stdout: a markdown table of every driver's run (falls, success and
// its Wilson interval, in-loop RMSE, tracking RMSE), what became of each driver's skill requests,
// and the trials that failed without a fall or saw an estimator go non-finite in shadow.
#include <string>
#include <vector>

#include "engine/lab/evaluation/eval_results.h"
#include "engine/lab/evaluation/scenario_run.h"
#include "engine/lab/evaluation/trial_log.h"

namespace set {

// file: the scenario as named on the command line; runs: scenario_runs of logs, one per driver.
std::string scenario_report(const std::string& file, const ScenarioRunSpec& spec, const std::vector<RunResult>& runs,
                            const std::vector<TrialLog>& logs);

// The skill requests of one driver's trials: each outcome's count; per skill that ran (in the
// order first requested) how many ran and succeeded, the mean apex, the mean flight time (take-off
// to landing, over those that flew) and how many came down on a body but the feet; the trials
// with a fall and how many stood up; "" when none of these.
std::string skill_request_summary(const std::string& driver, const std::vector<TrialLog>& logs);

}  // namespace set
