#pragma once
// Training settings (configs/training/*.json), read with ConfigReader: every key is required and
// checked against its range; unknown keys are errors.
#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "estimator/mlp/mlp_config.h"
#include "estimator/set/set_config.h"
#include "estimator/train/adamw.h"

namespace set {

struct TrainConfig {
  std::string model = "set";   // "set" or "mlp"; the "architecture" object is that model's config
  SetConfig set;
  MlpConfig mlp;
  int steps = 2000;            // optimizer steps
  int batch_size = 64;         // windows per step
  int chunk_size = 16;         // windows per gradient chunk; chunks are summed in a fixed order,
                               // so the result does not depend on the thread count
  int threads = 2;
  double learning_rate = 6e-4; // peak
  double min_learning_rate = 6e-5;
  int warmup_steps = 100;
  AdamWConfig adamw;
  double grad_clip = 1.0;      // global L2 norm; 0 = off
  double feedback_noise_std = 0.0;  // exposure bias: N(0, std) added to the fed-in o' tokens (normalized units)
  bool drop_command_inputs = false;  // the leak check: the 5 cmd inputs of o are 0 for the model (optional key)
  int eval_every = 100;        // steps between validations
  int val_windows = 1024;      // at most this many validation windows, evenly spread
  double val_fraction = 0.1;   // episodes
  double test_fraction = 0.1;
  uint64_t split_seed = 1;     // the episode split (eval uses the same one)
  uint64_t seed = 1;           // initialization, sampling, dropout, noise

  nlohmann::json to_json() const;
};

// Throws ConfigError naming the file and the key.
TrainConfig read_train_config(const std::filesystem::path& file);
TrainConfig parse_train_config(const nlohmann::json& json, const std::string& file);

}  // namespace set
