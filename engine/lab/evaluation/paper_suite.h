#pragma once
// eval --suite paper (docs/evaluation.md): the paper's Tables I–III and Fig. 4 re-measured on the
// shipped scenario templates, written to DIR as report.md, results.json, trials.jsonl (the raw
// per-trial logs every figure is computed from), traces and PNG figures.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "common/shard_parts.h"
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
// root/configs/evaluation/paper.json, loaded (throws as load_paper_config).
PaperConfig paper_config(const std::filesystem::path& root);
// The engine config with the stress condition's noise and randomization.
EngineConfig stressed(EngineConfig engine, const PaperConfig& paper);

struct PaperSuiteOptions {
  std::filesystem::path root, out;
  int trials = 0;  // 0: the config's
  uint64_t seed = 1;
  int threads = 2;
  bool progress = true;
  // --shard I/N: only the suite's trials j with j mod N = I (counted over every run's trials in plan
  // order), written to DIR as a part (part.json, trials.jsonl) for merge_paper_parts.
  Shard shard;
  // The tables to run (paper_tables(): I, I-learned, II, III); empty: all of them. The others'
  // cells say "left out".
  std::vector<std::string> tables;
  // Estimators beside the registry's kinds (e.g. torch:MODULE.pt), each a row of Tables I and III
  // and scored in shadow in Table II.
  std::vector<std::string> estimators;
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
  int threads = 0;
  // A merged run: each shard's {threads, wall_seconds}, in shard order (empty for a run in one go).
  std::vector<nlohmann::json> shards;
};

// Runs the suite and writes DIR/{report.md, results.json, trials.jsonl, traces-*.csv, *.png}; a
// shard writes its part to DIR instead, and its result holds only its own trials.
PaperSuiteResult run_paper_suite(const PaperSuiteOptions& options);

// What a run of the suite costs (eval --suite paper --plan), measured on this machine: trial 0 of
// every run timed (a run's trials cost about the same: the same task, estimators and length), times
// the run's trials, summed per task. Untimed (eval --suite paper --check): the counts only, the
// plan made and its weights loaded.
struct PaperCost {
  struct Task {
    std::string name;
    int trials = 0, mine = 0;  // in the suite, in this shard
    double cpu_seconds = 0, mine_cpu_seconds = 0;
  };
  std::vector<Task> tasks;
  int runs = 0, trials_per_cell = 0;
  double cpu_seconds() const;       // the whole suite's, on one thread
  double mine_cpu_seconds() const;  // this shard's
};
PaperCost measure_paper_cost(const PaperSuiteOptions& options, bool timed);

// Writes at out what the unsharded suite writes, from the parts' trials (read_parts checked that
// they make one run), replaying the traced trials on `threads`. The plan is made again here (for
// the parts' tables) and must match the parts' (the same weights, configs and source revision);
// otherwise PartError names what differs.
PaperSuiteResult merge_paper_parts(const Parts& parts, const std::filesystem::path& out,
                                   const std::filesystem::path& root, int threads);

}  // namespace set
