#pragma once
// Evaluation runs on scenario templates (docs/evaluation.md): one run = one driver on N trials
// drawn from a template; every listed estimator runs in shadow on the same trajectory and is
// scored over the whole episode and over skill windows (request to touchdown + 0.5 s); ticks after
// a fall are excluded and the fall counted. Trial i of a run with seed S plays the same drawn
// scenario and episode seed whichever estimator drives.
#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/progress_bar.h"
#include "common/shard.h"
#include "engine/robot/episode.h"
#include "engine/lab/evaluation/trial_log.h"
#include "engine/scenario/player.h"

namespace set {

struct ScenarioRunSpec {
  EngineConfig engine;  // noise and randomization as the run should have them
  PolicyConfig policy;
  std::string policy_name = "model";    // what drives: the model-based FSM or a learned policy's name
  std::string task;                     // names the run: walk, jump, backflip, sideflip, reset, ...
  std::string condition = "nominal";    // or "stress" (stronger noise and randomization)
  nlohmann::json scenario;              // the template
  std::string source;                   // its file, for messages
  std::vector<std::string> estimators;  // all shadowed, in this order
  std::string driver;                   // one of estimators
  bool teacher_forced = false;          // also score a teacher-forced twin ("NAME/tf") of each SET
  int trials = 1;
  uint64_t seed = 1;
  Shard shard;  // the trials this process runs (all by default)
};

// The name a scenario's runs go by (ScenarioRunSpec::task): its "name", else its file's stem.
std::string scenario_task_name(const nlohmann::json& scenario, const std::filesystem::path& file);

// Trial index of a run: values drawn from derive_seed("eval-scenario-values", seed, index), the
// episode seeded with derive_seed("eval-scenario", seed, index). Throws ScenarioError naming the
// file, the event and the field.
Scenario trial_scenario(const nlohmann::json& scenario, const std::string& source, const CommandRange& range,
                        uint64_t seed, int index);

// Draws every trial's scenario and checks its events against the policy (values, skills the
// policy has): a bad template fails here, before anything runs.
std::vector<Scenario> trial_scenarios(const ScenarioRunSpec& spec);

// Estimated against true o' at every estimator tick of one episode (for the trace plots).
struct Trace {
  std::vector<std::string> names;  // estimators, in spec order
  std::vector<double> time;        // s of scenario time
  std::vector<std::array<double, 4>> truth;
  std::vector<std::vector<std::array<double, 4>>> estimates;  // [tick][estimator]
  std::vector<bool> in_window, fallen;
};

TrialLog run_scenario_trial(const ScenarioRunSpec& spec, const Scenario& script, int index,
                            Trace* trace = nullptr);
// Every trial of the run's shard on threads (results in index order, the same for any thread count).
std::vector<TrialLog> run_scenario_trials(const ScenarioRunSpec& spec, int threads, ProgressBar* progress = nullptr);

}  // namespace set
