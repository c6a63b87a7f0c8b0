#pragma once
// Training the MLP baseline with the same loop as SET: the target is o' at the last step of each
// window of `history` observations; windows near an episode start repeat its first observation.
#include <string>

#include "estimator/train/trainer.h"

namespace set {

// config.model must be "mlp"; writes the best validation checkpoint to out_path (safetensors).
TrainResult train_mlp(const DatasetRows& data, const TrainConfig& config, const std::string& out_path,
                      const ProgressCallback& progress = nullptr, const TrainControl& control = {});

}  // namespace set
