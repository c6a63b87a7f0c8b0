// set-inspector train: train SET, the teacher-forced SET (set-tf) or the MLP on datasets.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/cli.h"
#include "app/commands.h"
#include "common/paths.h"
#include "engine/collect/offline_eval.h"
#include "engine/collect/progress_bar.h"
#include "engine/collect/provenance.h"
#include "engine/collect/training_data.h"
#include "estimator/io/safetensors.h"
#include "estimator/mlp/mlp_inference.h"
#include "estimator/set/set_inference.h"
#include "estimator/train/train_config.h"
#include "estimator/train/train_mlp.h"
#include "estimator/train/train_set.h"

namespace set::app {

namespace fs = std::filesystem;

namespace {

// FILE.safetensors -> FILE.loss.csv
fs::path loss_curve_path(const fs::path& out) {
  fs::path p = out;
  p.replace_extension(".loss.csv");
  return p;
}

void check_writable(const fs::path& out) {
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw cli::UsageError("--out " + out.string() + ": directory " + dir.string() + " does not exist");
  fs::path probe = out;
  probe += ".write-test";
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f) throw cli::UsageError("--out " + out.string() + ": cannot write in " + dir.string());
  std::fclose(f);
  fs::remove(probe, ec);
}

nlohmann::json rmse_json(const TargetRmse& r) {
  return {{"h", r.rmse[0]}, {"vx", r.rmse[1]}, {"vy", r.rmse[2]}, {"vz", r.rmse[3]}, {"rows", r.rows}};
}

}  // namespace

int train(const Argv& argv) {
  const std::vector<cli::Flag> flags = {
      {"model", "NAME", "set (SET with feedback noise), set-tf (teacher-forced, paper-faithful), mlp; kf needs no training", ""},
      {"data", "DIR[,DIR2...]", "dataset directories (from collect), concatenated", ""},
      {"out", "FILE", "weight file to write (.safetensors); the loss curve goes beside it as .loss.csv", ""},
      {"config", "FILE", "training config (default configs/training/<model>.json)", ""},
      {"threads", "N", "worker threads (the weights are the same for any count; default: the config's)", ""},
      {"steps", "N", "optimizer steps (default: the config's; warm-up and validation interval scale with it)", ""},
      {"seed", "S", "initialization and sampling seed (default: the config's)", ""},
      {"quiet", "", "no progress bar", ""},
  };
  cli::Args args(flags, argv);
  if (args.help()) {
    std::cout << cli::usage("train",
                            "Train an estimator on datasets. Keeps the best validation checkpoint, writes the loss\n"
                            "curve as CSV and reports the test-split RMSE per target, teacher-forced and\n"
                            "autoregressive (feeding back its own outputs).",
                            flags);
    return 0;
  }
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
  const fs::path config_file = args.has("config") ? fs::path(args.str("config")) : root / "configs" / "training" / (model + ".json");
  TrainConfig config = read_train_config(config_file);
  const std::string family = model == "mlp" ? "mlp" : "set";
  if (config.model != family)
    throw cli::UsageError(config_file.string() + ": model is '" + config.model + "', --model " + model + " needs '" + family + "'");
  if (model == "set-tf" && config.feedback_noise_std != 0)
    std::cerr << "note: " << config_file.string() << " has feedback_noise_std " << config.feedback_noise_std
              << "; set-tf is meant to be purely teacher-forced (0)\n";
  if (args.has("steps")) {
    const int steps = static_cast<int>(args.integer("steps", 1, 10'000'000));
    config.warmup_steps = static_cast<int>(std::lround(static_cast<double>(config.warmup_steps) * steps / config.steps));
    config.eval_every = std::max(1, std::min(config.eval_every, steps / 8));
    config.steps = steps;
  }
  if (args.has("threads")) config.threads = static_cast<int>(args.integer("threads", 1, 64));
  if (args.has("seed")) config.seed = static_cast<uint64_t>(args.integer("seed", 0, 2'000'000'000));

  std::vector<fs::path> dirs;
  try {
    for (const auto& d : split_list(args.str("data"), "--data")) dirs.emplace_back(d);
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
  }
  TrainingData data = load_training_data(dirs);
  const std::string data_policy_hash = data.policy_config_hash(), policy_hash_now = policy_config_hash(root);
  if (data_policy_hash == "mixed")
    std::cerr << "warning: the datasets come from different policy configs\n";
  else if (!data_policy_hash.empty() && data_policy_hash != policy_hash_now)
    std::cerr << "warning: the data was collected with policy config " << data_policy_hash << ", the policy is now "
              << policy_hash_now << ": collect again for weights that match the current policy\n";
  const Dataset& dataset = data.dataset;
  std::cerr << "training " << model << " on " << dataset.episodes() << " episodes, " << dataset.rows() << " rows; "
            << config.steps << " steps of " << config.batch_size << " windows, " << config.threads << " thread"
            << (config.threads == 1 ? "" : "s") << ", seed " << config.seed << "\n";

  fs::path partial = out;
  partial += ".partial";  // checkpoints land here; out appears only once training and scoring are done
  std::unique_ptr<ProgressBar> bar;
  if (!args.on("quiet")) bar = std::make_unique<ProgressBar>(true, "train " + model, config.steps);
  auto progress = [&](const TrainProgress& p) {
    if (!bar) return;
    char extra[160];
    std::snprintf(extra, sizeof extra, "loss %.4f  best val %.4f  lr %.2e", p.train_loss, p.best_val_loss, p.learning_rate);
    if (p.val_loss >= 0) {
      const bool tty = stderr_is_terminal();  // in a terminal, the line replaces the bar, which is redrawn below it
      std::fprintf(stderr, "%sstep %d/%d  train %.5f  val %.5f  best %.5f  lr %.2e  %s%s\n", tty ? "\r" : "", p.step,
                   p.total_steps, p.train_loss, p.val_loss, p.best_val_loss, p.learning_rate,
                   format_duration(p.seconds).c_str(), tty ? "\033[K" : "");
    }
    if (p.val_loss >= 0 || p.step % 5 == 0 || p.step == p.total_steps) bar->set(p.step, extra);
  };
  TrainResult result = model == "mlp" ? train_mlp(dataset, config, partial.string(), progress)
                                      : train_set(dataset, config, partial.string(), progress);
  bar.reset();

  // Score the best checkpoint on the test episodes, as it runs in the loop.
  std::unique_ptr<Estimator> estimator;
  if (model == "mlp") estimator = MlpEstimator::load(partial, model);
  else estimator = SetEstimator::load(partial, model);
  nlohmann::json test = nullptr;
  TargetRmse tf, ar;
  if (!result.split.test.empty()) {
    tf = offline_rmse(*estimator, dataset, result.split.test, FeedbackMode::TeacherForced);
    ar = offline_rmse(*estimator, dataset, result.split.test, FeedbackMode::Autoregressive);
    test = {{"episodes", result.split.test.size()}, {"teacher_forced", rmse_json(tf)}, {"autoregressive", rmse_json(ar)}};
  }

  TensorFile weights = read_safetensors(partial);
  nlohmann::json sources = nlohmann::json::array();
  for (const auto& s : data.sources) sources.push_back(s.to_json());
  const GitRevision git = git_revision(root);
  weights.metadata["estimator"] = model;
  weights.metadata["data"] = sources.dump();
  weights.metadata["policy_config_hash"] = data_policy_hash;
  weights.metadata["policy_config_hash_at_training"] = policy_hash_now;
  weights.metadata["git_revision"] = git.commit + (git.dirty ? " (dirty)" : "");
  weights.metadata["test_rmse"] = test.dump();
  weights.metadata["train_summary"] = nlohmann::json{{"best_step", result.best_step},
                                                     {"best_val_loss", result.best_val_loss},
                                                     {"initial_val_loss", result.initial_val_loss},
                                                     {"mean_predictor_val_loss", result.mean_predictor_val_loss},
                                                     {"sequences_per_second", result.sequences_per_second},
                                                     {"threads", config.threads}}
                                          .dump();
  write_safetensors(out, weights);
  std::error_code ec;
  fs::remove(partial, ec);
  write_loss_curve_csv(loss_curve_path(out).string(), result);

  std::printf("wrote %s (%.1f MB) and %s\n", out.string().c_str(), static_cast<double>(fs::file_size(out)) / 1e6,
              loss_curve_path(out).string().c_str());
  std::printf("best validation loss %.5f at step %d (normalized MSE; start %.5f, mean predictor %.5f); %.0f sequences/s\n",
              result.best_val_loss, result.best_step, result.initial_val_loss, result.mean_predictor_val_loss,
              result.sequences_per_second);
  if (result.split.test.empty()) {
    std::printf("no test split (test_fraction 0 or too few episodes): no test RMSE\n");
  } else {
    std::printf("test RMSE over %zu episodes, %lld rows:\n", result.split.test.size(), static_cast<long long>(tf.rows));
    std::printf("  teacher-forced   %s\n", format_rmse(tf).c_str());
    std::printf("  autoregressive   %s%s\n", format_rmse(ar).c_str(),
                model == "mlp" ? "  (the MLP feeds nothing back: the same)" : "");
  }
  return 0;
}

}  // namespace set::app
