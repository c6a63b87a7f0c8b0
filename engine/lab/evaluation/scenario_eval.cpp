#include "engine/lab/evaluation/scenario_eval.h"

#include <chrono>

#include "common/progress_bar.h"

namespace set {

std::vector<TrialLog> run_each_driver(ScenarioRunSpec spec, int threads, bool progress) {
  const long mine = static_cast<long>(spec.shard.items(spec.trials).size());
  std::vector<TrialLog> logs;
  ProgressBar bar(progress, "eval " + spec.task, mine * static_cast<long>(spec.estimators.size()));
  for (const auto& driver : spec.estimators) {
    spec.driver = driver;
    auto run_logs = run_scenario_trials(spec, threads, &bar);
    logs.insert(logs.end(), run_logs.begin(), run_logs.end());
  }
  return logs;
}

double time_one_trial(ScenarioRunSpec spec) {
  spec.driver = spec.estimators[0];
  const Scenario first = trial_scenarios(spec)[0];
  run_scenario_trial(spec, first, 0);  // loads the weights: untimed
  const auto start = std::chrono::steady_clock::now();
  run_scenario_trial(spec, first, 0);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace set
