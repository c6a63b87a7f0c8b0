#pragma once
// One training run as `set-inspector train` does it: datasets in, the best validation checkpoint
// scored on the test episodes (teacher-forced and autoregressive), provenance written into the
// weight file's metadata, the loss curve beside it. The weight file appears only at the end
// (checkpoints go to "<out>.partial").
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "engine/lab/collect/offline_eval.h"
#include "estimator/train/train_config.h"
#include "estimator/train/trainer.h"

namespace set {

struct TrainRunOptions {
  std::string model;                         // set | set-tf | mlp
  std::vector<std::filesystem::path> data;   // dataset directories, concatenated
  std::filesystem::path out;                 // FILE.safetensors
  TrainConfig config;
  std::filesystem::path root;                // for the policy config hash and git revision
  ProgressCallback progress;                 // may be null
  std::function<void(const std::string&)> warn;  // notes on the data's policy config (stale, mixed); may be null
};

struct TrainRunResult {
  TrainResult train;
  bool has_test = false;          // false when the split has no test episodes
  TargetRmse test_teacher_forced, test_autoregressive;
  std::filesystem::path loss_curve;
  std::string data_policy_config_hash, policy_config_hash_now;
  int episodes = 0;
  int64_t rows = 0;
};

// FILE.safetensors -> FILE.loss.csv
std::filesystem::path loss_curve_path(const std::filesystem::path& out);

// Throws std::invalid_argument for a model the config does not train, FormatError for bad data.
TrainRunResult run_training(const TrainRunOptions& options);

}  // namespace set
