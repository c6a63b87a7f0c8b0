#pragma once
// results.json (docs/evaluation.md, "results.json"): one entry of `runs` per driver and task, every number
// a function of that run's trial logs, so a reader (and tests/lab) can recompute it from
// trials.jsonl.
#include <array>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/lab/evaluation/bootstrap.h"
#include "engine/lab/evaluation/trial_log.h"

namespace set {

struct RunResult {
  std::string estimator, task;  // estimator: the driver
  std::string condition = "nominal";
  int trials = 0;
  uint64_t seed = 0;
  std::array<double, 4> rmse{};  // the driver's own, in the loop: h, vx, vy, vz
  std::map<std::string, std::array<double, 4>> shadow_rmse, window_rmse;  // every estimator scored
  std::map<std::string, int64_t> shadow_ticks, window_ticks;
  // 95 % bootstrap intervals over trials (seeded by the run's seed) of rmse, shadow_rmse, window_rmse.
  std::array<Interval, 4> rmse_ci{};
  std::map<std::string, std::array<Interval, 4>> shadow_rmse_ci, window_rmse_ci;
  // Each estimator's whole-episode errors per trial, in trial order, for paired comparisons (not in JSON).
  std::map<std::string, std::vector<SquaredErrors>> shadow_per_trial;
  std::array<double, 3> tracking_rmse{};  // vx, vy, yaw rate
  int64_t tracking_ticks = 0;
  int attempts = 0, successes = 0;  // skill requests (or, with none, trials) and their successes
  double success_rate = 0;
  std::array<double, 2> success_ci{0, 1};  // Wilson 95 %
  int falls = 0, stand_ups = 0, missed_resets = 0, false_resets = 0;
  std::optional<double> reset_success_rate;  // stand-ups / falls; none without falls
  int diverged = 0;   // trials whose simulation blew up (ended there, failed)
  int failures = 0;   // trials failed without a fall (TrialLog::failure), the diverged among them
  std::map<std::string, int> estimator_faults;  // per estimator: trials where its estimate went non-finite
};

// The bootstrap every run's intervals use: 2000 resamples, seeded by the run's seed.
BootstrapOptions run_bootstrap(uint64_t seed);

// Aggregates a run's logs: RMSE = sqrt(Σ squared error / Σ ticks) over all trials; success over
// skill requests when the scenario has skills, else over trials (a trial succeeds with no fall
// and no failure).
RunResult summarize_run(const std::vector<TrialLog>& logs, const std::string& driver, const std::string& task,
                        uint64_t seed, const std::string& condition = "nominal");

nlohmann::json to_json(const RunResult& run);

// The runs of eval --scenario: one per driver, in the order given, from the logs of its trials
// (logs in any order; each driver's sorted by trial index). Throws std::invalid_argument when a
// driver does not have exactly `trials` logs, one per index.
std::vector<RunResult> scenario_runs(const std::vector<TrialLog>& logs, const std::vector<std::string>& drivers,
                                     const std::string& task, uint64_t seed, int trials);
// results.json of eval --scenario (docs/evaluation.md, "results.json").
nlohmann::json scenario_results(const std::string& scenario, uint64_t seed, int trials,
                                const std::vector<std::string>& estimators, const std::vector<RunResult>& runs,
                                const std::filesystem::path& root);

// The hashes of the weight files the estimators load, and the datasets their metadata names.
nlohmann::json provenance_of(const std::vector<std::string>& estimators, const std::filesystem::path& root);

void write_trials_jsonl(const std::filesystem::path& file, const std::vector<TrialLog>& logs);
std::vector<TrialLog> read_trials_jsonl(const std::filesystem::path& file);  // throws naming the file and line

}  // namespace set
