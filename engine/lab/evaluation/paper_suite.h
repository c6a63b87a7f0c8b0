#pragma once
// eval --suite paper (issue "Evaluation"): the paper's Tables I–III and Fig. 4 re-measured on the
// shipped scenario templates, written to DIR as report.md, results.json, trials.jsonl (the raw
// per-trial logs every figure is computed from), traces and PNG figures.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/lab/evaluation/eval_results.h"
#include "engine/lab/evaluation/scenario_run.h"

namespace set {

// configs/evaluation/paper.json: the default N and the stand-in for the real world of Table III.
struct PaperConfig {
  int trials = 32;           // per cell (task × driver)
  double noise_scale = 1.5;  // × every sensor noise scale and bias walk
  std::array<double, 2> friction{0.3, 1.0}, payload_mass{0.0, 1.5}, motor_strength{0.85, 1.15},
      pd_gain_scale{0.85, 1.15};
};
PaperConfig load_paper_config(const std::filesystem::path& file);  // throws ConfigError naming file and key
// The engine config with the stress condition's noise and randomization.
EngineConfig stressed(EngineConfig engine, const PaperConfig& paper);

struct PaperSuiteOptions {
  std::filesystem::path root, out;
  int trials = 0;  // 0: the config's
  uint64_t seed = 1;
  int threads = 2;
  bool progress = true;
};

// One planned run, or a cell that cannot run and why.
struct PlannedRun {
  ScenarioRunSpec spec;
  std::string unavailable;  // "" if it runs
};

struct PaperSuiteResult {
  std::vector<RunResult> runs;
  std::vector<PlannedRun> plan;  // in order; runs[i] belongs to the i-th available entry
  std::vector<TrialLog> logs;
  std::vector<std::string> notes;  // name resolutions, missing weights and skills
  nlohmann::json provenance;
  std::map<std::string, std::string> resolved;  // "set" -> "set:walk"
  int trials = 0;
  double seconds = 0;  // wall time of the runs
};

// Runs the suite and writes DIR/{report.md, results.json, trials.jsonl, traces-*.csv, *.png}.
PaperSuiteResult run_paper_suite(const PaperSuiteOptions& options);

}  // namespace set
