#include "engine/lab/collect/train_run.h"

#include <stdexcept>

#include "common/provenance.h"
#include "engine/lab/collect/training_data.h"
#include "estimator/io/safetensors.h"
#include "estimator/mlp/mlp_inference.h"
#include "estimator/set/set_inference.h"
#include "estimator/train/train_mlp.h"
#include "estimator/train/train_set.h"

namespace set {

namespace fs = std::filesystem;

fs::path loss_curve_path(const fs::path& out) {
  fs::path p = out;
  p.replace_extension(".loss.csv");
  return p;
}

namespace {

nlohmann::json rmse_json(const TargetRmse& r) {
  return {{"h", r.rmse[0]}, {"vx", r.rmse[1]}, {"vy", r.rmse[2]}, {"vz", r.rmse[3]}, {"rows", r.rows}};
}

}  // namespace

TrainRunResult run_training(const TrainRunOptions& o) {
  const std::string family = o.model == "mlp" ? "mlp" : "set";
  if (o.model != "set" && o.model != "set-tf" && o.model != "mlp")
    throw std::invalid_argument("unknown model '" + o.model + "' (set, set-tf, mlp)");
  if (o.config.model != family)
    throw std::invalid_argument("the training config is for '" + o.config.model + "', model " + o.model + " needs '" +
                                family + "'");
  TrainingData data = load_training_data(o.data);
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
  run.train = family == "mlp" ? train_mlp(data.dataset, o.config, partial.string(), o.progress)
                              : train_set(data.dataset, o.config, partial.string(), o.progress);

  // The best checkpoint, scored on the test episodes as it runs in the loop.
  std::unique_ptr<Estimator> estimator;
  if (family == "mlp") estimator = MlpEstimator::load(partial, o.model);
  else estimator = SetEstimator::load(partial, o.model);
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
  weights.metadata["train_summary"] = nlohmann::json{{"best_step", t.best_step},
                                                     {"best_val_loss", t.best_val_loss},
                                                     {"initial_val_loss", t.initial_val_loss},
                                                     {"mean_predictor_val_loss", t.mean_predictor_val_loss},
                                                     {"sequences_per_second", t.sequences_per_second},
                                                     {"threads", o.config.threads}}
                                          .dump();
  write_safetensors(o.out, weights);
  std::error_code ec;
  fs::remove(partial, ec);
  run.loss_curve = loss_curve_path(o.out);
  write_loss_curve_csv(run.loss_curve.string(), t);
  return run;
}

}  // namespace set
