#pragma once
// Training settings (configs/training/*.json), read with ConfigReader: every key is required and
// checked against its range; unknown keys are errors.
#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "estimator/mlp/mlp_config.h"
#include "estimator/set/set_config.h"
#include "estimator/nn/adamw.h"

namespace set {

// Unrolled (pushforward) training of SET (docs/estimators.md, "Unrolled training"): after the
// teacher-forced pass, `steps` more passes each feed back the previous pass's predictions as the
// o' tokens; the loss is the last pass's. steps 0 = off (the optional key "unroll" is absent).
struct UnrollConfig {
  int steps = 0;
  bool gradient = false;  // backpropagate through the fed-back predictions into the earlier passes
};

// The plateau stop: the run ends after `patience` validations in a row that do not beat the best
// validation loss by more than min_delta. patience 0 = off (the optional key "stop" is absent): the
// step budget alone ends the run. The learning-rate schedule always spans the whole budget.
struct StopConfig {
  int patience = 0;
  double min_delta = 0;
};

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
  double huber_delta = 0.0;    // > 0: the Huber loss with this δ (normalized units, huber_loss.h); 0: squared error (optional key)
  bool drop_command_inputs = false;  // the leak check: the 5 cmd inputs of o are 0 for the model (optional key)
  UnrollConfig unroll;         // SET only (optional key)
  StopConfig stop;             // optional key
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
