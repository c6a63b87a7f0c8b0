// set-inspector train: train SET, the teacher-forced SET (set-tf) or the MLP on datasets, or
// (--policy rl-walk) the walking policy with PPO on the simulator.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/cli.h"
#include "app/commands.h"
#include "app/stop_signals.h"
#include "common/output_path.h"
#include "common/paths.h"
#include "common/progress_bar.h"
#include "common/text.h"
#include "engine/lab/training/train_run.h"
#include "engine/lab/training/training_data.h"
#include "engine/lab/training/walk_train_run.h"
#include "engine/policy/walk_policy_io.h"
#include "engine/robot/config.h"
#include "estimator/registry/registry.h"
#include "estimator/train/huber_loss.h"
#include "estimator/train/train_config.h"

namespace set::app {

namespace fs = std::filesystem;

namespace {

void check_writable(const fs::path& out) {
  try {
    check_output_file(out);
  } catch (const OutputPathError& e) {
    throw cli::UsageError(std::string("--out: ") + e.what());
  }
}

}  // namespace

namespace {

// --policy rl-walk: PPO on the walking env (engine/lab/training/walk_train_run.h).
int run_train_policy(const cli::Args& args) {
  const std::string policy = args.str("policy");
  if (policy != "rl-walk") throw cli::UsageError("unknown --policy '" + policy + "' (rl-walk)");
  args.refuse_given({"model", "data", "steps"}, "with --policy (it trains on the simulator, not on datasets)");
  if (args.str("out").empty()) throw cli::UsageError("--out DIR is required (the run folder)");
  const fs::path out = args.str("out");
  if (fs::exists(out) && !fs::is_directory(out)) throw cli::UsageError("--out " + out.string() + ": not a folder");

  const fs::path root = default_root();
  const fs::path config_file =
      args.has("config") ? fs::path(args.str("config")) : root / "configs" / "training" / "rl_walk.json";
  RlWalkRunOptions run;
  run.config = read_rl_walk_config(config_file);
  if (args.has("iterations")) args.read("iterations", run.config.iterations, 1, 100'000'000);
  if (args.has("threads")) args.read("threads", run.config.trainer.threads, 1, 256);
  if (args.has("seed")) args.read("seed", run.config.trainer.seed, 0, 2'000'000'000);
  if (args.has("checkpoint-seconds")) args.read("checkpoint-seconds", run.config.checkpoint_seconds, 1.0, 1e6);
  if (args.has("observations")) {
    const auto set = walk_observations_from_name(args.str("observations"));
    if (!set)
      throw cli::UsageError("--observations: unknown set '" + args.str("observations") + "' (" +
                            join(walk_observation_names()) + ")");
    run.config.env.io.observations = *set;
  }
  run.engine = load_engine_config(root);
  run.out = out;
  run.resume = args.on("resume");
  if (args.has("init-from")) run.init_from = args.str("init-from");

  const RlWalkConfig& c = run.config;
  const long long per_iteration = static_cast<long long>(c.trainer.num_envs) * c.trainer.ppo.steps_per_env;
  std::cerr << (run.resume              ? "resuming"
                : run.init_from.empty() ? "training"
                                        : "warm-starting")
            << " rl-walk (" << walk_observations_name(c.env.io.observations) << ", obs " << c.env.obs_dim() << ") into "
            << out.string() << ": " << c.iterations << " iterations of " << c.trainer.num_envs << " envs x "
            << c.trainer.ppo.steps_per_env << " steps (" << per_iteration << " env steps each), physics "
            << c.env.physics_hz << " Hz, policy " << c.env.policy_hz << " Hz, " << c.trainer.threads << " thread"
            << (c.trainer.threads == 1 ? "" : "s") << ", seed " << c.trainer.seed << "\n";
  const bool quiet = args.on("quiet");
  std::unique_ptr<ProgressBar> bar;
  run.progress = [&](const RlWalkProgress& p) {
    if (!quiet && !bar) bar = std::make_unique<ProgressBar>(true, "train rl-walk", p.total_iterations);
    const IterationStats& s = p.stats;
    if (s.iteration % 10 == 0 || p.checkpointed || s.iteration == p.total_iterations) {
      const bool tty = stderr_is_terminal();
      std::fprintf(stderr,
                   "%siteration %d/%d  steps %lld  return %.3f  length %.0f  vx rmse %.3f  vy rmse %.3f  yaw rmse %.3f  "
                   "std %.3f  lr %.1e  %.0f steps/s  %s%s%s\n",
                   tty ? "\r" : "", s.iteration, p.total_iterations, s.env_steps, s.mean_episode_return,
                   s.mean_episode_length, p.vx_rmse, p.vy_rmse, p.yaw_rate_rmse, s.action_std, s.ppo.learning_rate,
                   s.steps_per_second, format_duration(p.wall_seconds).c_str(), p.checkpointed ? "  (checkpoint)" : "",
                   tty ? "\033[K" : "");
    }
    if (bar) {
      char extra[96];
      std::snprintf(extra, sizeof extra, "return %.2f  vx rmse %.3f", s.mean_episode_return, p.vx_rmse);
      bar->set(s.iteration, extra);
    }
  };
  // SIGINT/SIGTERM end the run after its iteration with a checkpoint (resume goes on from it).
  const StopSignals stop_signals;
  run.stop = [] { return stop_requested().load(); };
  RlWalkResult r;
  try {
    r = run_rl_walk_training(run);
  } catch (const RlRunError& e) {
    throw cli::UsageError(e.what());
  }
  bar.reset();
  if (r.stopped)
    std::printf("stopped by a signal after iteration %d, checkpoint written: --resume goes on from it\n", r.iterations);
  std::printf("wrote %s/{checkpoint,policy}.safetensors and curve.csv: %d iterations, %lld env steps in %s; "
              "last return %.3f, vx rmse %.3f, vy rmse %.3f\n",
              out.string().c_str(), r.iterations, r.env_steps, format_duration(r.wall_seconds).c_str(),
              r.last.stats.mean_episode_return, r.last.vx_rmse, r.last.vy_rmse);
  return r.stopped ? 130 : 0;
}

int run_train(const cli::Args& args) {
  if (args.has("policy")) {
    if (args.given("model")) throw cli::UsageError("give --model (an estimator) or --policy, not both");
    return run_train_policy(args);
  }
  args.refuse_given({"iterations", "init-from", "observations"}, "without --policy");
  const std::string model = args.str("model");
  if (model == "kf") {
    std::cout << "kf needs no training: the Kalman filter is configured by configs/estimators/kf.json (noise "
                 "parameters, stance trust), not by weights.\n";
    return 2;
  }
  const std::string trainable = join(trainable_kind_names());
  const EstimatorKind* kind = find_estimator_kind(model);
  if (!kind || !kind->trains())
    throw cli::UsageError(model.empty() ? "--model is required (" + trainable + ")"
                                        : "unknown --model '" + model + "' (" + trainable + "; kf needs no training)");
  if (args.str("data").empty()) throw cli::UsageError("--data DIR[,DIR2...] is required");
  if (args.str("out").empty()) throw cli::UsageError("--out FILE.safetensors is required");
  const fs::path out = args.str("out");
  if (out.extension() != ".safetensors") throw cli::UsageError("--out " + out.string() + ": must end in .safetensors");
  check_writable(out);

  const fs::path root = default_root();
  const fs::path config_file =
      args.has("config") ? fs::path(args.str("config")) : root / "configs" / "training" / (model + ".json");
  TrainConfig config = read_train_config(config_file);
  if (config.model != kind->trains_as)
    throw cli::UsageError(config_file.string() + ": model is '" + config.model + "', --model " + model + " needs '" +
                          kind->trains_as + "'");
  if (model == "set-tf" && config.feedback_noise_std != 0)
    std::cerr << "note: " << config_file.string() << " has feedback_noise_std " << config.feedback_noise_std
              << "; set-tf is meant to be purely teacher-forced (0)\n";
  if (args.has("steps")) {
    const int steps = static_cast<int>(args.integer("steps", 1, 10'000'000));
    config.warmup_steps =
        static_cast<int>(std::lround(static_cast<double>(config.warmup_steps) * steps / config.steps));
    config.eval_every = std::max(1, std::min(config.eval_every, steps / 8));
    config.steps = steps;
  }
  if (args.has("threads")) args.read("threads", config.threads, 1, 64);
  if (args.has("seed")) args.read("seed", config.seed, 0, 2'000'000'000);

  TrainRunOptions run;
  run.model = model;
  run.out = out;
  run.config = config;
  run.root = root;
  run.resume = args.on("resume");
  if (args.has("checkpoint-seconds")) args.read("checkpoint-seconds", run.state_every_seconds, 1.0, 1e6);
  for (const auto& d : cli::split_list(args.str("data"), "--data")) run.data.emplace_back(d);
  std::cerr << (run.resume ? "resuming " : "training ") << model << " on " << args.str("data") << ": " << config.steps
            << " steps of " << config.batch_size << " windows, " << config.threads << " thread"
            << (config.threads == 1 ? "" : "s") << ", seed " << config.seed << "\n";
  std::unique_ptr<ProgressBar> bar;  // made at the first step, after the data's notes
  const bool quiet = args.on("quiet");
  int first_step = 0;  // a resumed run's bar counts the steps of this process, so that its ETA holds
  run.progress = [&](const TrainProgress& p) {
    if (quiet) return;
    if (!bar) {
      first_step = p.step - 1;
      bar = std::make_unique<ProgressBar>(
          true, "train " + model + (first_step > 0 ? " from step " + std::to_string(first_step) : ""),
          p.total_steps - first_step);
    }
    char extra[160];
    std::snprintf(extra, sizeof extra, "loss %.4f  best val %.4f  lr %.2e", p.train_loss, p.best_val_loss,
                  p.learning_rate);
    if (p.val_loss >= 0) {
      const bool tty = stderr_is_terminal();  // in a terminal, the line replaces the bar, which is redrawn below it
      std::fprintf(stderr, "%sstep %d/%d  train %.5f  val %.5f  best %.5f  lr %.2e  %s%s\n", tty ? "\r" : "", p.step,
                   p.total_steps, p.train_loss, p.val_loss, p.best_val_loss, p.learning_rate,
                   format_duration(p.seconds).c_str(), tty ? "\033[K" : "");
    }
    if (p.val_loss >= 0 || p.step % 5 == 0 || p.step == p.total_steps) bar->set(p.step - first_step, extra);
  };
  run.warn = [&](const std::string& w) { std::cerr << "warning: " << w << "\n"; };
  // SIGINT/SIGTERM end the run after its step with the resumable state written (--resume goes on from it).
  const StopSignals stop_signals;
  run.stop = [] { return stop_requested().load(); };
  TrainRunResult r;
  try {
    r = run_training(run);
  } catch (const std::invalid_argument& e) {
    if (!run.resume) throw;
    throw cli::UsageError(std::string("--resume: ") + e.what());
  }
  bar.reset();
  if (r.stopped) {
    std::printf("stopped by a signal after step %d, state written to %s: --resume goes on from it\n",
                r.train.steps_done, training_state_path(out).string().c_str());
    return 130;
  }
  const TrainResult& result = r.train;
  const TargetRmse &tf = r.test_teacher_forced, &ar = r.test_autoregressive;

  std::printf("wrote %s (%.1f MB) and %s; trained on %d episodes, %lld rows\n", out.string().c_str(),
              static_cast<double>(fs::file_size(out)) / 1e6, r.loss_curve.string().c_str(), r.episodes,
              static_cast<long long>(r.rows));
  std::printf("validation curve: %s, %s\n", r.validation_curve.string().c_str(), r.validation_figure.string().c_str());
  if (result.plateaued)
    std::printf("stopped at step %d of %d: %d validations without an improvement over min_delta\n", result.steps_done,
                config.steps, config.stop.patience);
  std::printf("best validation loss %.5f at step %d (%s; start %.5f); mean predictor %.5f (normalized MSE); %.0f "
              "sequences/s\n",
              result.best_val_loss, result.best_step, training_loss_name(config.huber_delta).c_str(),
              result.initial_val_loss, result.mean_predictor_val_loss, result.sequences_per_second);
  if (!r.has_test) {
    std::printf("no test split (test_fraction 0 or too few episodes): no test RMSE\n");
  } else {
    std::printf("test RMSE over %zu episodes, %lld rows:\n", result.split.test.size(), static_cast<long long>(tf.rows));
    std::printf("  teacher-forced   %s\n", format_rmse(tf).c_str());
    std::printf("  autoregressive   %s%s\n", format_rmse(ar).c_str(),
                kind->feeds_back ? "" : "  (it feeds nothing back: the same)");
  }
  return 0;
}

}  // namespace

cli::Command train_command() {
  return {
      "train",
      "Train an estimator (set, set-tf, mlp) on datasets, or the walking policy with PPO (--policy rl-walk).",
      "Train an estimator on datasets. Keeps the best validation checkpoint, writes the loss\n"
      "curve as CSV, the validation curve as CSV and PNG, and reports the test-split RMSE per\n"
      "target, teacher-forced and autoregressive (feeding back its own outputs). The run writes a\n"
      "resumable state every --checkpoint-seconds; SIGINT/SIGTERM (Ctrl-C) end it after the current\n"
      "step with that state (exit status 130), and --resume continues it bit-identically.\n\n"
      "With --policy rl-walk: train the walking policy with PPO on privileged states in the\n"
      "simulator (configs/training/rl_walk.json). --out DIR receives checkpoint.safetensors\n"
      "(every checkpoint_seconds and at the end), policy.safetensors (the deployable actor and\n"
      "observation normalizer), run.json and curve.csv; --resume continues a run from its\n"
      "checkpoint bit-identically. SIGINT/SIGTERM (Ctrl-C) end the run after its current iteration\n"
      "with a checkpoint (exit status 130).",
      {
          {"model", "NAME",
           "set (SET with feedback noise), set-tf (teacher-forced, paper-faithful), mlp; kf needs no training", ""},
          {"policy", "NAME", "rl-walk: train the walking policy with PPO instead of an estimator", ""},
          {"data", "DIR[,DIR2...]", "dataset directories (from collect), concatenated", ""},
          {"out", "FILE|DIR",
           "weight file to write (.safetensors; the loss curve goes beside it as .loss.csv); with --policy the run "
           "folder",
           ""},
          {"config", "FILE", "training config (default configs/training/<model>.json, or rl_walk.json with --policy)",
           ""},
          cli::threads_flag("worker threads (the weights are the same for any count; default: the config's)", ""),
          {"iterations", "N", "--policy: PPO iterations in all, resumed ones included (default: the config's)", ""},
          {"observations", "SET",
           "--policy: what the policy reads, in place of the config's: ground_true (o and the true o'), blind (o "
           "only: the paper's w/o Estimator) or implicit (the last 20 o: the paper's Implicit)",
           ""},
          {"resume", "",
           "continue a stopped run: --policy, the run in --out from its checkpoint; --model, the run of --out from "
           "FILE.safetensors.partial.state (the same config and data; the same bits as an uninterrupted run)",
           ""},
          {"init-from", "RUN",
           "--policy: start a new run from another run's weights and normalizer (its folder or checkpoint), with "
           "this run's config (e.g. configs/training/rl_walk_pushes.json): a fine-tune",
           ""},
          {"checkpoint-seconds", "S",
           "wall time between checkpoints (--policy: default the config's; --model: the resumable state, default 60)",
           ""},
          {"steps", "N", "optimizer steps (default: the config's; warm-up and validation interval scale with it)", ""},
          cli::seed_flag("initialization and sampling seed (default: the config's)", ""),
          cli::quiet_flag(),
      },
      run_train};
}

}  // namespace set::app
