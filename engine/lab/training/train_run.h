#pragma once
// One training run as `set-inspector train` does it: datasets in, the best validation checkpoint
// scored on the test episodes (teacher-forced and autoregressive), provenance written into the
// weight file's metadata, the loss curve, the validation curve and its figure beside it. The weight
// file appears only at the end (checkpoints go to "<out>.partial", the resumable state to
// "<out>.partial.state"; a run that is stopped keeps both, and `resume` goes on from them).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "engine/lab/training/offline_eval.h"
#include "estimator/registry/registry.h"
#include "estimator/train/train_config.h"
#include "estimator/train/trainer.h"

namespace set {

struct TrainRunOptions {
  std::string model;                         // a kind that trains (estimator/registry/registry.h): set | set-tf | mlp | ...
  std::vector<std::filesystem::path> data;   // dataset directories, concatenated
  std::filesystem::path out;                 // FILE.safetensors
  TrainConfig config;
  std::filesystem::path root;                // for the policy config hash and git revision
  ProgressCallback progress;                 // may be null
  std::function<void(const std::string&)> warn;  // notes on the data's policy config (stale, mixed); may be null
  bool resume = false;                       // continue the run stopped at <out>.partial.state
  double state_every_seconds = 60;           // wall time between writes of the resumable state
  int state_every_steps = 0;                 // and/or steps between them (0: not by steps)
  std::function<bool()> stop;                // polled after each step: true stops the run, resumable; may be null
};

struct TrainRunResult {
  TrainResult train;
  bool stopped = false;           // stopped before the budget: no weight file yet, the state kept for resume
  bool has_test = false;          // false when the split has no test episodes
  TargetRmse test_teacher_forced, test_autoregressive;
  std::filesystem::path loss_curve, validation_curve, validation_figure;
  std::string data_policy_config_hash, policy_config_hash_now;
  int episodes = 0;
  int64_t rows = 0;
};

// FILE.safetensors -> FILE.loss.csv (every step), FILE.curve.csv and FILE.curve.png (every validation),
// FILE.safetensors.partial.state (the resumable state while the run goes on)
std::filesystem::path loss_curve_path(const std::filesystem::path& out);
std::filesystem::path validation_curve_path(const std::filesystem::path& out, const std::string& extension);
std::filesystem::path training_state_path(const std::filesystem::path& out);

// The registry's entry for a model that trains; std::invalid_argument naming the models that
// train for any other name.
const EstimatorKind* trainable_kind(const std::string& model);
// The kinds that train (set, set-tf, mlp, ...), in the registry's order.
std::vector<std::string> trainable_kind_names();

// Throws std::invalid_argument for a model that does not train or that the config is not for,
// FormatError for bad data.
TrainRunResult run_training(const TrainRunOptions& options);

}  // namespace set
