#pragma once
// The training loop shared by SET and the MLP: split by episode, normalization from the training
// split, minibatches of windows that never cross an episode start, AdamW with warm-up + cosine,
// global-norm clipping, validation every N steps, the best validation checkpoint written as
// safetensors, an optional plateau stop, and a resumable state (TrainControl). Gradients are
// computed per chunk of windows on `threads` threads and summed in chunk order, so a seed gives
// the same weights for any thread count. The data is any DatasetRows (estimator/dataset_rows.h):
// each batch's windows are read from it when sampled, so what the loop holds beside the model is
// the episode index, one batch and the validation windows (at most val_windows); the same data in
// memory or on disk gives the same weights.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimator/dataset.h"
#include "estimator/nn/params.h"
#include "estimator/train/train_config.h"

namespace set {

// Normalized windows, row-major: (count, steps, dim).
struct WindowBatch {
  int count = 0;
  int steps = 0;
  const float* obs = nullptr;      // (count, steps, obs_dim)
  const float* priv_in = nullptr;  // (count, steps, priv_dim) o' tokens fed in (noisy when asked)
  const float* target = nullptr;   // (count, steps, priv_dim) true o'
};

// What the loop needs from a model. Worker w (< threads) may run concurrently with other workers.
class TrainableModel {
 public:
  virtual ~TrainableModel() = default;
  virtual const ParamList& params() const = 0;
  virtual int window_steps() const = 0;          // steps per training window
  virtual bool pads_episode_start() const = 0;   // windows may start before the episode (oldest row repeated)
  virtual int targets_per_window() const = 0;    // predicted o' per window (SET: all steps; MLP: 1)
  virtual std::vector<float> init_params(uint64_t seed) const = 0;
  virtual void prepare_workers(int workers) = 0;
  // Sum of squared errors over the chunk; when grad is given, adds loss_scale * d(sum)/d(params).
  virtual double loss(const float* params, const WindowBatch& chunk, double dropout_p, uint64_t dropout_seed,
                      double loss_scale, float* grad, int worker) = 0;
  virtual double dropout() const = 0;
  virtual void save(const std::string& path, const std::vector<float>& params, const Normalization& norm,
                    const nlohmann::json& training_meta) const = 0;
};

struct TrainProgress {
  int step = 0;  // optimizer steps done
  int total_steps = 0;
  double train_loss = 0;      // MSE, normalized units, this step's batch
  double val_loss = -1;       // MSE on the validation windows; -1 when not evaluated at this step
  double best_val_loss = -1;
  double learning_rate = 0;
  double grad_norm = 0;
  double seconds = 0;         // since training started
};
using ProgressCallback = std::function<void(const TrainProgress&)>;

// How a run checkpoints, resumes and is stopped from outside; none of it changes the weights.
struct TrainControl {
  std::string state_path;          // the resumable state (safetensors); empty: none is written
  int state_every_steps = 0;       // write it every N steps; 0: not by steps
  double state_every_seconds = 0;  // write it every S seconds of wall time; 0: not by time
  bool resume = false;             // continue the run saved in state_path (the same config and data)
  std::function<bool()> stop;      // polled after each step; true ends the run there, the state written
};

struct TrainResult {
  bool stopped = false;        // ended by TrainControl::stop before the budget (resume goes on)
  bool plateaued = false;      // ended by the config's plateau stop
  int steps_done = 0;
  double initial_val_loss = 0;
  double best_val_loss = 0;
  int best_step = 0;
  double mean_predictor_val_loss = 0;  // MSE of always predicting the training mean
  double sequences_per_second = 0;
  std::vector<TrainProgress> curve;    // one row per step
  DatasetSplit split;
  Normalization normalization;
  std::vector<float> best_params;
};

// Runs the loop; writes the best checkpoint to out_path each time validation improves. A resumed
// run ends with the same bits as one that ran uninterrupted.
// Throws FormatError / std::invalid_argument with context when the data cannot make a window, or
// when the state to resume is missing or is for another config.
TrainResult train_model(TrainableModel& model, const DatasetRows& data, const TrainConfig& config,
                        const std::string& out_path, const ProgressCallback& progress,
                        const TrainControl& control = {});

// Trains a Model (a TrainableModel made from its config and the training config) named model_name
// in config.model, its config given the dataset's dimensions and checked first.
template <typename Model, typename ModelConfig>
TrainResult train_model_of(const std::string& model_name, ModelConfig model_config, const DatasetRows& data,
                           const TrainConfig& config, const std::string& out_path, const ProgressCallback& progress,
                           const TrainControl& control) {
  const std::string who = "train_" + model_name;
  if (config.model != model_name)
    throw std::invalid_argument(who + ": config.model is '" + config.model + "', not '" + model_name + "'");
  model_config.obs_dim = data.obs_dim;
  model_config.priv_dim = data.priv_dim;
  model_config.validate(who);
  Model model(model_config, config);
  return train_model(model, data, config, out_path, progress, control);
}

// step,train_loss,val_loss,best_val_loss,learning_rate,grad_norm,seconds (val empty when not run).
void write_loss_curve_csv(const std::string& path, const TrainResult& result);
// The validation curve, one row per validation: step,val_loss,best_val_loss,train_loss,learning_rate,seconds
// (train_loss the mean over the steps since the previous validation).
void write_validation_curve_csv(const std::string& path, const TrainResult& result);

}  // namespace set
