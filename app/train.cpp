// set-inspector train: train SET, the teacher-forced SET (set-tf) or the MLP on datasets.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/cli.h"
#include "app/commands.h"
#include "common/output_path.h"
#include "common/paths.h"
#include "common/progress_bar.h"
#include "engine/lab/collect/train_run.h"
#include "engine/lab/collect/training_data.h"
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

int run_train(const cli::Args& args) {
  const std::string model = args.str("model");
  if (model == "kf") {
    std::cout << "kf needs no training: the Kalman filter is configured by configs/estimators/kf.json (noise "
                 "parameters, stance trust), not by weights.\n";
    return 2;
  }
  if (model != "set" && model != "set-tf" && model != "mlp")
    throw cli::UsageError(model.empty() ? "--model is required (set, set-tf, mlp)"
                                        : "unknown --model '" + model + "' (set, set-tf, mlp; kf needs no training)");
  if (args.str("data").empty()) throw cli::UsageError("--data DIR[,DIR2...] is required");
  if (args.str("out").empty()) throw cli::UsageError("--out FILE.safetensors is required");
  const fs::path out = args.str("out");
  if (out.extension() != ".safetensors") throw cli::UsageError("--out " + out.string() + ": must end in .safetensors");
  check_writable(out);

  const fs::path root = default_root();
  const fs::path config_file =
      args.has("config") ? fs::path(args.str("config")) : root / "configs" / "training" / (model + ".json");
  TrainConfig config = read_train_config(config_file);
  const std::string family = model == "mlp" ? "mlp" : "set";
  if (config.model != family)
    throw cli::UsageError(config_file.string() + ": model is '" + config.model + "', --model " + model + " needs '" +
                          family + "'");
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
  for (const auto& d : cli::split_list(args.str("data"), "--data")) run.data.emplace_back(d);
  std::cerr << "training " << model << " on " << args.str("data") << ": " << config.steps << " steps of "
            << config.batch_size << " windows, " << config.threads << " thread" << (config.threads == 1 ? "" : "s")
            << ", seed " << config.seed << "\n";
  std::unique_ptr<ProgressBar> bar;  // made at the first step, after the data's notes
  const bool quiet = args.on("quiet");
  run.progress = [&](const TrainProgress& p) {
    if (quiet) return;
    if (!bar) bar = std::make_unique<ProgressBar>(true, "train " + model, p.total_steps);
    char extra[160];
    std::snprintf(extra, sizeof extra, "loss %.4f  best val %.4f  lr %.2e", p.train_loss, p.best_val_loss,
                  p.learning_rate);
    if (p.val_loss >= 0) {
      const bool tty = stderr_is_terminal();  // in a terminal, the line replaces the bar, which is redrawn below it
      std::fprintf(stderr, "%sstep %d/%d  train %.5f  val %.5f  best %.5f  lr %.2e  %s%s\n", tty ? "\r" : "", p.step,
                   p.total_steps, p.train_loss, p.val_loss, p.best_val_loss, p.learning_rate,
                   format_duration(p.seconds).c_str(), tty ? "\033[K" : "");
    }
    if (p.val_loss >= 0 || p.step % 5 == 0 || p.step == p.total_steps) bar->set(p.step, extra);
  };
  run.warn = [&](const std::string& w) { std::cerr << "warning: " << w << "\n"; };
  const TrainRunResult r = run_training(run);
  bar.reset();
  const TrainResult& result = r.train;
  const TargetRmse &tf = r.test_teacher_forced, &ar = r.test_autoregressive;

  std::printf("wrote %s (%.1f MB) and %s; trained on %d episodes, %lld rows\n", out.string().c_str(),
              static_cast<double>(fs::file_size(out)) / 1e6, r.loss_curve.string().c_str(), r.episodes,
              static_cast<long long>(r.rows));
  std::printf(
      "best validation loss %.5f at step %d (normalized MSE; start %.5f, mean predictor %.5f); %.0f sequences/s\n",
      result.best_val_loss, result.best_step, result.initial_val_loss, result.mean_predictor_val_loss,
      result.sequences_per_second);
  if (!r.has_test) {
    std::printf("no test split (test_fraction 0 or too few episodes): no test RMSE\n");
  } else {
    std::printf("test RMSE over %zu episodes, %lld rows:\n", result.split.test.size(), static_cast<long long>(tf.rows));
    std::printf("  teacher-forced   %s\n", format_rmse(tf).c_str());
    std::printf("  autoregressive   %s%s\n", format_rmse(ar).c_str(),
                model == "mlp" ? "  (the MLP feeds nothing back: the same)" : "");
  }
  return 0;
}

}  // namespace

cli::Command train_command() {
  return {
      "train",
      "Train an estimator (set, set-tf, mlp) on datasets and write weights.",
      "Train an estimator on datasets. Keeps the best validation checkpoint, writes the loss\n"
      "curve as CSV and reports the test-split RMSE per target, teacher-forced and\n"
      "autoregressive (feeding back its own outputs).",
      {
          {"model", "NAME",
           "set (SET with feedback noise), set-tf (teacher-forced, paper-faithful), mlp; kf needs no training", ""},
          {"data", "DIR[,DIR2...]", "dataset directories (from collect), concatenated", ""},
          {"out", "FILE", "weight file to write (.safetensors); the loss curve goes beside it as .loss.csv", ""},
          {"config", "FILE", "training config (default configs/training/<model>.json)", ""},
          cli::threads_flag("worker threads (the weights are the same for any count; default: the config's)", ""),
          {"steps", "N", "optimizer steps (default: the config's; warm-up and validation interval scale with it)", ""},
          cli::seed_flag("initialization and sampling seed (default: the config's)", ""),
          cli::quiet_flag(),
      },
      run_train};
}

}  // namespace set::app
