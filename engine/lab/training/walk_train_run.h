#pragma once
// One PPO run of the walking policy as `set-inspector train --policy rl-walk` does it
// (configs/training/rl_walk.json): WalkEnvs on a PpoTrainer, and in the output folder
//   checkpoint.safetensors  the trainer's whole state (rl/ppo_checkpoint.h), every
//                           checkpoint_seconds of wall time and at the end
//   run.json                beside it: the run's config, the checkpoint's iteration and wall time
//                           (and "init_from": the checkpoint and iteration a warm start began from)
//   policy.safetensors      the deployable policy at each checkpoint: the actor's tensors
//                           ("actor.layers.<i>.*", "actor.log_std"), the observation normalizer as
//                           "normalizer.mean" and "normalizer.std" (sqrt of the variance; the policy
//                           normalizes clamp((x - mean) / (std + epsilon), +-clip)), and in the
//                           metadata the run config, the normalizer's JSON, obs_dim, act_dim, the
//                           observation set and the iteration
//   curve.csv               one row per iteration (walk_curve_header())
//   curve.png               at each checkpoint: return and tracking RMSE against env steps
//   run.lock                the training process's pid while it runs (a second run there is refused)
// options.stop ends a run early with a checkpoint at the iteration it stopped after.
// resume continues from checkpoint.safetensors bit-identically (the same rows, the same weights
// as a run without the break); the curve's rows past the checkpoint are dropped first.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/lab/figures/training_curves.h"
#include "engine/lab/rl/walk_env.h"
#include "engine/robot/config.h"
#include "rl/ppo_trainer.h"

namespace set {

struct RlWalkConfig {
  PpoTrainerConfig trainer;
  WalkEnvConfig env;
  int iterations = 1000;
  double checkpoint_seconds = 300;  // wall time between checkpoints

  nlohmann::json to_json() const;
};
// {"trainer": ..., "env": ..., "iterations": N, "checkpoint_seconds": S}; every key required,
// unknown keys are errors (ConfigError naming the file and key).
RlWalkConfig parse_rl_walk_config(const nlohmann::json& json, const std::string& file);
RlWalkConfig read_rl_walk_config(const std::filesystem::path& file);

// A refusal of the run's inputs (a folder that already holds a run, a missing or foreign
// checkpoint): the CLI prints it as a usage error.
struct RlRunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RlWalkProgress {
  IterationStats stats;
  double vx_rmse = 0, vy_rmse = 0, yaw_rate_rmse = 0;  // tracking, over the iteration's steps
  double wall_seconds = 0;                             // of the whole run, resumes included
  int total_iterations = 0;
  bool checkpointed = false;  // a checkpoint was written after this iteration
};

struct RlWalkRunOptions {
  EngineConfig engine;  // robot, sensors, randomization (the env sets its own rates)
  RlWalkConfig config;
  std::filesystem::path out;  // the run folder (made if missing)
  bool resume = false;
  // A new run that starts from another run's weights and normalizer (its folder or its
  // checkpoint.safetensors; rl/ppo_checkpoint.h's warm start), with this run's own
  // config; run.json records it as "init_from". Empty: from scratch. Not with resume.
  std::filesystem::path init_from;
  std::function<void(const RlWalkProgress&)> progress;  // after each iteration; may be null
  // Asked after each iteration (may be null): true writes a checkpoint and ends the run there, to
  // be resumed later (a signal, the end of a session).
  std::function<bool()> stop;
};

struct RlWalkResult {
  int iterations = 0;
  long long env_steps = 0;
  double wall_seconds = 0;
  RlWalkProgress last;
  bool stopped = false;  // by options.stop, before config.iterations
};

std::string walk_curve_header();
// A run's curve.csv as a TrainingCurve named name. Throws RlRunError naming the file for one that
// is missing, has another header or a row that does not parse.
TrainingCurve read_walk_curve(const std::filesystem::path& file, const std::string& name);
RlWalkResult run_rl_walk_training(const RlWalkRunOptions& options);

// The deployable policy file's actor and normalizer (written by run_rl_walk_training).
void write_walk_policy(const PpoTrainer& trainer, const RlWalkConfig& config, const std::filesystem::path& file);

}  // namespace set
