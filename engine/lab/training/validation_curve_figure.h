#pragma once
// The PNG of an estimator's training run: the validation loss, its best so far and the mean
// training loss between validations against the optimizer step, on a log scale.
#include <filesystem>
#include <string>

#include "estimator/train/trainer.h"

namespace set {

// Throws std::runtime_error naming the file when it cannot be written.
// loss_name labels the axis (training_loss_name).
void plot_validation_curve(const std::filesystem::path& file, const TrainResult& result, const std::string& title,
                           const std::string& loss_name);

}  // namespace set
