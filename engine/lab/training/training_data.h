#pragma once
// The datasets a model is trained on: one or more dataset directories concatenated in the order
// given (their episodes keep their tasks), with the provenance recorded in the weight file; in
// memory (TrainingData) or on disk (DiskTrainingData, estimator/disk_dataset.h: the episode index
// held, the rows read when asked for; what `train` uses).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimator/dataset.h"
#include "estimator/disk_dataset.h"

namespace set {

struct DatasetSource {
  std::filesystem::path dir;
  std::string hash;                // dataset_hash(dir): the .npy files
  std::string policy_config_hash;  // from its meta.json ("" when it records none)
  std::string git_revision;
  std::string task;
  std::string driver;              // the estimator that drove the policy while collecting (truth: stage-2 data)
  int episodes = 0;
  int64_t rows = 0;
  nlohmann::json to_json() const;
};

struct TrainingSources {
  std::vector<DatasetSource> sources;
  // The policy config hash the data came from: the one every source agrees on, "mixed" when
  // they differ, "" when none records it.
  std::string policy_config_hash() const;
};

struct TrainingData : TrainingSources {
  Dataset dataset;  // meta: {"sources": [...]}
};

struct DiskTrainingData : TrainingSources {
  DiskDataset dataset;
};

// Throws FormatError naming the directory (missing, bad, dims that differ between sources).
TrainingData load_training_data(const std::vector<std::filesystem::path>& dirs);
// The same datasets on disk, checked as load_training_data checks them except for the values
// themselves (a value that is not finite is refused when its row is read).
DiskTrainingData open_training_data(const std::vector<std::filesystem::path>& dirs);

}  // namespace set
