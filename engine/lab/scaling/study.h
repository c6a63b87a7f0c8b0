#pragma once
// The machinery a data-scaling study and the exposure-bias table share: the truth-driven data, the
// draw of held-out test episodes and nested training subsets (study_draw.h), and one job per
// (method, size): train the method's config on the size's subset, then score the best checkpoint
// on the test episodes (teacher-forced and autoregressive, per episode, whole and skill rows) and,
// when trials are asked for, in the loop on eval's scenarios (the estimator driving the policy).
//
// Everything lives under one output folder:
//   study.json                 the settings that shape the results: the data and its hashes, the draw,
//                              the budget, the methods' configs, the in-loop trials with the hashes of
//                              their scenarios and of the policy config (a re-run with others is refused)
//   subsets/<n>/               the training subset of size n, a dataset (written by its first job)
//   jobs/<method>-<n>.safetensors (+ .loss.csv, .curve.csv, .curve.png)   the trained weights
//   jobs/<method>-<n>.json     the job's scores: a job with this file is finished and is skipped
// A job cut off while training keeps train's resumable state (<weights>.partial.state) and the
// re-run resumes it, so a study stopped anywhere ends with the same bits as one never stopped.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/lab/evaluation/trial_log.h"
#include "engine/lab/scaling/episode_errors.h"
#include "engine/lab/scaling/study_draw.h"
#include "engine/lab/training/training_data.h"
#include "estimator/train/train_config.h"

namespace set {

// What one method trains: a model kind (set, set-tf, mlp) with its training config.
struct StudyMethod {
  std::string name;    // in file names and CSV: set, mlp, set-noise-0.1, ...
  std::string label;   // in tables: "SET", "SET, feedback noise 0.1", ...
  std::string model;   // the kind it trains and runs as
  std::string source;  // where its config comes from, for the tables: "configs/training/set.json"
  std::string change;  // what replaces that config's values, for the tables ("feedback_noise_std 0.1"); "" if none
  TrainConfig config;  // with the study's budget applied (apply_study_budget)
};

// The budget rule every job of a study follows: the same optimizer steps for every method and
// size (warm-up and the validation interval scale with the steps as `train --steps` scales them),
// the plateau stop, no test split inside the subset (the study's test episodes are held out
// before it), and the threads.
struct StudyBudget {
  int steps = 2000;
  int patience = 4;  // validations without an improvement over min_delta; 0: no plateau stop
  double min_delta = 0;
  int threads = 2;
};
TrainConfig apply_study_budget(TrainConfig config, const StudyBudget& budget);

// A method trained from the config `file` with the study's budget applied; its source is the file
// relative to `root` where it lies inside it (as the tables print it), else the path as given.
StudyMethod study_method(const std::string& name, const std::string& label, const std::string& model,
                         const std::filesystem::path& file, const std::filesystem::path& root,
                         const StudyBudget& budget);

// The in-loop part of a job: `trials` trials of each scenario template (configs/scenarios/<task>.json)
// with the job's estimator driving, trial i the same scenario and episode seed for every job.
struct InLoopSpec {
  std::vector<std::string> tasks;  // scenario names
  int trials = 0;                  // 0: no in-loop scoring
  uint64_t seed = 1;
};

struct StudyOptions {
  std::filesystem::path root;               // configs/ and assets/
  std::vector<std::filesystem::path> data;  // truth-driven datasets, concatenated
  std::filesystem::path out;
  int test_episodes = 0;  // 0: default_test_episodes
  uint64_t seed = 1;      // the draw (and the bootstrap)
  StudyBudget budget;
  InLoopSpec in_loop;
  std::function<void(const std::string&)> log;  // progress lines; may be null
  std::function<bool()> stop;                   // polled after every training step and between jobs; may be null
  std::function<double()> clock;                // seconds, for the ETA; null: a steady clock
};

struct InLoopScores {
  std::string task;
  std::vector<SquaredErrors> whole, window;  // per trial, the driver's own errors up to a fall
  int falls = 0;
};

struct JobScores {
  std::string method;
  int size = 0;      // training episodes (training and validation split of the subset)
  int64_t rows = 0;  // their rows
  int steps_done = 0, best_step = 0;
  double best_val_loss = 0;
  bool plateaued = false;
  std::string shared_with;  // another method whose training this one is (the same model and config)
  std::vector<EpisodeErrors> teacher_forced, autoregressive;  // per test episode
  std::vector<InLoopScores> in_loop;
  nlohmann::json to_json() const;
  static JobScores from_json(const nlohmann::json& j);
};

// A study's data and draw, loaded and checked once, and its jobs.
class Study {
 public:
  // Opens the data (its episode index: the rows stay on disk), checks that it is truth-driven and
  // draws the episodes; nothing is written before run(). Throws std::invalid_argument with a clear
  // message for bad options (a test count out of range, data not driven by the truth, a missing
  // scenario), FormatError for bad data.
  Study(StudyOptions options, std::vector<StudyMethod> methods, const nlohmann::json& settings);

  const StudyDraw& draw() const { return draw_; }
  const DiskTrainingData& data() const { return data_; }
  const std::vector<StudyMethod>& methods() const { return methods_; }
  bool has_skill_rows() const { return !skill_.empty(); }
  const InLoopSpec& in_loop() const { return options_.in_loop; }  // the tasks resolved
  // Throws std::invalid_argument naming the size and the pool when a size is more than the pool
  // holds or below 3 (train needs a training and a validation episode); call before any job runs.
  void check_sizes(const std::vector<int>& sizes) const;

  // Throws std::invalid_argument for an output folder holding another study's settings; then runs
  // (or reads back, when finished) every job of sizes x methods, the smaller sizes first; false
  // when stopped before all were done. scores[size index][method index] is filled for done jobs.
  bool run(const std::vector<int>& sizes, std::vector<std::vector<JobScores>>& scores);

  std::filesystem::path job_file(const std::string& method, int size) const;     // jobs/<method>-<n>.json
  std::filesystem::path weight_file(const std::string& method, int size) const;  // jobs/<method>-<n>.safetensors
  std::filesystem::path subset_dir(int size) const;                              // subsets/<n>

  // The jobs that ran (trained or scored) in this process, in order, "<method>-<n>".
  const std::vector<std::string>& jobs_run() const { return jobs_run_; }

 private:
  bool run_job(const StudyMethod& method, int size, const std::string& progress, double& eta_steps_left,
               JobScores& scores);
  void record_settings() const;  // writes study.json, or checks the one there
  void write_subset(int size) const;
  void log(const std::string& line) const;
  double now() const;

  StudyOptions options_;
  std::vector<StudyMethod> methods_;
  std::vector<int> shared_with_;  // per method: the earlier method it shares a training with, or -1
  DiskTrainingData data_;         // the rows stay on disk
  std::vector<bool> skill_;
  StudyDraw draw_;
  nlohmann::json recorded_;  // what study.json holds
  std::vector<std::string> jobs_run_;
  double started_ = 0;
  long steps_done_here_ = 0;
};

}  // namespace set
