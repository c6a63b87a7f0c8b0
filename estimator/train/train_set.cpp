#include "estimator/train/train_set.h"

#include <stdexcept>

#include "estimator/set/set_unroll.h"
#include "estimator/train/huber_loss.h"

namespace set {

namespace {

class SetTrainable : public TrainableModel {
 public:
  SetTrainable(const SetConfig& c, const TrainConfig& t)
      : config_(c), layout_(make_set_layout(c)), unroll_(t.unroll), huber_delta_(t.huber_delta) {}
  const ParamList& params() const override { return layout_.params; }
  int window_steps() const override { return config_.context; }
  bool pads_episode_start() const override { return false; }
  int targets_per_window() const override { return config_.context; }
  std::vector<float> init_params(uint64_t seed) const override { return init_set_params(config_, seed); }
  void prepare_workers(int workers) override {
    caches_.resize(workers);
    if (unroll_.steps > 0) unroll_caches_.resize(workers);
    fit_targets_.assign(workers, HuberTargets(huber_delta_));
  }
  double dropout() const override { return config_.dropout; }
  double loss(const float* params, const WindowBatch& chunk, double dropout_p, uint64_t dropout_seed, double scale,
              float* grad, int worker) override {
    SetBatch<float> batch{chunk.count, chunk.steps, chunk.obs, chunk.priv_in, chunk.target};
    if (unroll_.steps > 0) {  // validation scores the same unrolled loss, so the best checkpoint is the best unrolled
      SetUnrollCache<float>& cache = unroll_caches_[worker];
      double loss = set_unrolled_forward(config_, layout_, params, batch, unroll_.steps, dropout_p, dropout_seed, cache);
      const SetBatch<float> fit = with_fitted_targets(cache.passes.back().pred, batch, worker, loss);
      if (grad)
        set_unrolled_backward(config_, layout_, params, fit, cache, unroll_.gradient, static_cast<float>(scale),
                              grad);
      return loss;
    }
    SetCache<float>& cache = caches_[worker];
    double loss = set_forward(config_, layout_, params, batch, dropout_p, dropout_seed, cache);
    const SetBatch<float> fit = with_fitted_targets(cache.pred, batch, worker, loss);
    if (grad) set_backward(config_, layout_, params, fit, cache, static_cast<float>(scale), grad);
    return loss;
  }
  void save(const std::string& path, const std::vector<float>& params, const Normalization& norm,
            const nlohmann::json& meta) const override {
    save_set_model(path, {config_, norm, params}, meta);
  }

 private:
  // The batch with the targets the backward pass fits (huber_loss.h); loss becomes the Huber loss.
  SetBatch<float> with_fitted_targets(const RowMat<float>& pred, const SetBatch<float>& batch, int worker,
                                      double& loss) {
    SetBatch<float> out = batch;
    if (batch.target)
      out.target = fit_targets_[worker].fit(pred.data(), batch.target, static_cast<size_t>(pred.size()), loss);
    return out;
  }

  SetConfig config_;
  SetLayout layout_;
  UnrollConfig unroll_;
  double huber_delta_;
  std::vector<HuberTargets> fit_targets_;
  std::vector<SetCache<float>> caches_;
  std::vector<SetUnrollCache<float>> unroll_caches_;
};

}  // namespace

TrainResult train_set(const DatasetRows& data, const TrainConfig& config, const std::string& out_path,
                      const ProgressCallback& progress, const TrainControl& control) {
  return train_model_of<SetTrainable>("set", config.set, data, config, out_path, progress, control);
}

}  // namespace set
