#include "estimator/train/train_mlp.h"

#include <stdexcept>

#include "estimator/mlp/mlp_model.h"
#include "estimator/train/huber_loss.h"

namespace set {

namespace {

class MlpTrainable : public TrainableModel {
 public:
  MlpTrainable(const MlpConfig& c, const TrainConfig& t)
      : config_(c), layout_(make_mlp_layout(c)), huber_delta_(t.huber_delta) {}
  const ParamList& params() const override { return layout_.params; }
  int window_steps() const override { return config_.history; }
  bool pads_episode_start() const override { return true; }
  int targets_per_window() const override { return 1; }
  std::vector<float> init_params(uint64_t seed) const override { return init_mlp_params(config_, seed); }
  void prepare_workers(int workers) override {
    caches_.resize(workers);
    targets_.resize(workers);
    fit_targets_.assign(workers, HuberTargets(huber_delta_));
  }
  double dropout() const override { return config_.dropout; }
  double loss(const float* params, const WindowBatch& chunk, double dropout_p, uint64_t dropout_seed, double scale,
              float* grad, int worker) override {
    // (count, steps, obs_dim) is already (count, steps obs_dim): the stacked input, newest last.
    const int pd = config_.priv_dim, steps = chunk.steps;
    std::vector<float>& target = targets_[worker];
    target.resize(static_cast<size_t>(chunk.count) * pd);
    for (int i = 0; i < chunk.count; ++i)
      std::copy_n(chunk.target + (static_cast<size_t>(i) * steps + steps - 1) * pd, pd, &target[static_cast<size_t>(i) * pd]);
    MlpCache<float>& cache = caches_[worker];
    double loss = mlp_forward(config_, layout_, params, chunk.count, chunk.obs, target.data(), dropout_p, dropout_seed, cache);
    const float* fitted = fit_targets_[worker].fit(cache.pred.data(), target.data(), target.size(), loss);  // huber_loss.h
    if (grad) mlp_backward(config_, layout_, params, chunk.count, chunk.obs, fitted, cache, static_cast<float>(scale), grad);
    return loss;
  }
  void save(const std::string& path, const std::vector<float>& params, const Normalization& norm,
            const nlohmann::json& meta) const override {
    save_mlp_model(path, {config_, norm, params}, meta);
  }

 private:
  MlpConfig config_;
  MlpLayout layout_;
  double huber_delta_;
  std::vector<MlpCache<float>> caches_;
  std::vector<std::vector<float>> targets_;
  std::vector<HuberTargets> fit_targets_;
};

}  // namespace

TrainResult train_mlp(const DatasetRows& data, const TrainConfig& config, const std::string& out_path,
                      const ProgressCallback& progress, const TrainControl& control) {
  return train_model_of<MlpTrainable>("mlp", config.mlp, data, config, out_path, progress, control);
}

}  // namespace set
