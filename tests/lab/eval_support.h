#pragma once
// Helpers for the evaluation tests: a temporary folder, the shipped templates, the project's configs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/paths.h"
#include "engine/lab/evaluation/paper_suite.h"
#include "tests/common/temp_dir.h"

namespace set::eval_test {

namespace fs = std::filesystem;

using set::test::TempDir;

inline fs::path scenario_file(const std::string& task) { return project_root() / "configs" / "scenarios" / (task + ".json"); }

inline ScenarioRunSpec spec_for(const std::string& task, std::vector<std::string> estimators, const std::string& driver,
                                int trials = 1) {
  ScenarioRunSpec s;
  s.engine = load_engine_config(project_root());
  s.policy = policy_config_for(s.engine);
  s.task = task;
  s.source = scenario_file(task).string();
  s.scenario = read_scenario_json(scenario_file(task));
  s.estimators = std::move(estimators);
  s.driver = driver;
  s.trials = trials;
  s.seed = 3;
  return s;
}

}  // namespace set::eval_test
