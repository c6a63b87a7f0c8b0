#pragma once
// Training SET (docs/estimators.md, "Training"): MSE on normalized targets over all H positions of each window,
// o' tokens teacher-forced from the data, optionally with Gaussian noise (feedback_noise_std) so
// the model learns to live with its own imperfect outputs fed back at deployment, optionally
// unrolled (config.unroll: its own predictions fed back, set_unroll.h).
#include <string>

#include "estimator/train/trainer.h"

namespace set {

// config.model must be "set"; writes the best validation checkpoint to out_path (safetensors).
TrainResult train_set(const DatasetRows& data, const TrainConfig& config, const std::string& out_path,
                      const ProgressCallback& progress = nullptr, const TrainControl& control = {});

}  // namespace set
