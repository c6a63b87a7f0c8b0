#include "engine/lab/training/train_run.h"

#include <stdexcept>

#include "common/provenance.h"
#include "common/text.h"
#include "engine/lab/training/training_data.h"
#include "engine/lab/training/validation_curve_figure.h"
#include "estimator/io/safetensors.h"
#include "estimator/train/huber_loss.h"

namespace set {

namespace fs = std::filesystem;

fs::path loss_curve_path(const fs::path& out) {
  fs::path p = out;
  p.replace_extension(".loss.csv");
  return p;
}

fs::path validation_curve_path(const fs::path& out, const std::string& extension) {
  fs::path p = out;
  p.replace_extension(".curve" + extension);
  return p;
}

fs::path training_state_path(const fs::path& out) {
  fs::path p = out;
  p += ".partial.state";
  return p;
}

namespace {

nlohmann::json rmse_json(const TargetRmse& r) {
  return {{"h", r.rmse[0]}, {"vx", r.rmse[1]}, {"vy", r.rmse[2]}, {"vz", r.rmse[3]}, {"rows", r.rows}};
}

}  // namespace

std::vector<std::string> trainable_kind_names() {
  return estimator_kind_names([](const EstimatorKind& k) { return k.trains(); });
}

const EstimatorKind* trainable_kind(const std::string& model) {
  const EstimatorKind* kind = find_estimator_kind(model);
  if (!kind || !kind->trains()) {
    const std::string trainable = join(trainable_kind_names());
    throw std::invalid_argument(
        (model.empty() ? std::string("no model given") : "model '" + model + "' " + (kind ? "does not train" : "is unknown")) +
        " (models that train: " + trainable + ")");
  }
  return kind;
}

TrainRunResult run_training(const TrainRunOptions& o) {
  const EstimatorKind* kind = trainable_kind(o.model);
  if (o.config.model != kind->trains_as)
    throw std::invalid_argument("the training config is for '" + o.config.model + "', model " + o.model + " needs '" +
                                kind->trains_as + "'");
  DiskTrainingData data = open_training_data(o.data);
  TrainRunResult run;
  run.episodes = data.dataset.episodes();
  run.rows = data.dataset.rows();
  run.data_policy_config_hash = data.policy_config_hash();
  run.policy_config_hash_now = policy_config_hash(o.root);
  if (o.warn) {
    if (run.data_policy_config_hash == "mixed")
      o.warn("the datasets come from different policy configs");
    else if (run.data_policy_config_hash.empty())
      o.warn("the datasets record no policy config hash");
    else if (run.data_policy_config_hash != run.policy_config_hash_now)
      o.warn("the data was collected with policy config " + run.data_policy_config_hash +
                          ", the policy is now " + run.policy_config_hash_now +
                          ": collect again for weights that match the current policy");
  }

  fs::path partial = o.out;
  partial += ".partial";
  TrainControl control;
  control.state_path = training_state_path(o.out).string();
  control.state_every_seconds = o.state_every_seconds;
  control.state_every_steps = o.state_every_steps;
  control.resume = o.resume;
  control.stop = o.stop;
  run.train = kind->train(data.dataset, o.config, partial.string(), o.progress, control);
  if (run.train.stopped) {
    run.stopped = true;
    return run;
  }

  // The best checkpoint, scored on the test episodes as it runs in the loop.
  std::unique_ptr<Estimator> estimator = kind->make({o.root, partial, o.model});
  nlohmann::json test = nullptr;
  if (!run.train.split.test.empty()) {
    run.has_test = true;
    run.test_teacher_forced = offline_rmse(*estimator, data.dataset, run.train.split.test, FeedbackMode::TeacherForced);
    run.test_autoregressive = offline_rmse(*estimator, data.dataset, run.train.split.test, FeedbackMode::Autoregressive);
    test = {{"episodes", run.train.split.test},
            {"teacher_forced", rmse_json(run.test_teacher_forced)},
            {"autoregressive", rmse_json(run.test_autoregressive)}};
  }

  TensorFile weights = read_safetensors(partial);
  nlohmann::json sources = nlohmann::json::array();
  for (const auto& s : data.sources) sources.push_back(s.to_json());
  const GitRevision git = git_revision(o.root);
  const TrainResult& t = run.train;
  weights.metadata["estimator"] = o.model;
  weights.metadata["data"] = sources.dump();
  weights.metadata["policy_config_hash"] = run.data_policy_config_hash;
  weights.metadata["policy_config_hash_at_training"] = run.policy_config_hash_now;
  weights.metadata["git_revision"] = git.commit + (git.dirty ? " (dirty)" : "");
  weights.metadata["test_rmse"] = test.dump();
  nlohmann::json summary = {{"best_step", t.best_step},
                            {"best_val_loss", t.best_val_loss},
                            {"initial_val_loss", t.initial_val_loss},
                            {"mean_predictor_val_loss", t.mean_predictor_val_loss},
                            {"sequences_per_second", t.sequences_per_second},
                            {"threads", o.config.threads}};
  if (t.plateaued) summary["plateau_stop_step"] = t.steps_done;  // only when the stop rule ended the run
  weights.metadata["train_summary"] = summary.dump();
  write_safetensors(o.out, weights);
  std::error_code ec;
  fs::remove(partial, ec);
  fs::remove(control.state_path, ec);
  run.loss_curve = loss_curve_path(o.out);
  write_loss_curve_csv(run.loss_curve.string(), t);
  run.validation_curve = validation_curve_path(o.out, ".csv");
  write_validation_curve_csv(run.validation_curve.string(), t);
  run.validation_figure = validation_curve_path(o.out, ".png");
  plot_validation_curve(run.validation_figure, t, o.model + " training: " + o.out.filename().string(),
                        training_loss_name(o.config.huber_delta));
  return run;
}

}  // namespace set
