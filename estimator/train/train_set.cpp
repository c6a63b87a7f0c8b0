#include "estimator/train/train_set.h"

#include <stdexcept>

#include "estimator/set/set_forward.h"

namespace set {

namespace {

class SetTrainable : public TrainableModel {
 public:
  explicit SetTrainable(const SetConfig& c) : config_(c), layout_(make_set_layout(c)) {}
  const ParamList& params() const override { return layout_.params; }
  int window_steps() const override { return config_.context; }
  bool pads_episode_start() const override { return false; }
  int targets_per_window() const override { return config_.context; }
  std::vector<float> init_params(uint64_t seed) const override { return init_set_params(config_, seed); }
  void prepare_workers(int workers) override { caches_.resize(workers); }
  double dropout() const override { return config_.dropout; }
  double loss(const float* params, const WindowBatch& chunk, double dropout_p, uint64_t dropout_seed, double scale,
              float* grad, int worker) override {
    SetBatch<float> batch{chunk.count, chunk.steps, chunk.obs, chunk.priv_in, chunk.target};
    SetCache<float>& cache = caches_[worker];
    double sse = set_forward(config_, layout_, params, batch, dropout_p, dropout_seed, cache);
    if (grad) set_backward(config_, layout_, params, batch, cache, static_cast<float>(scale), grad);
    return sse;
  }
  void save(const std::string& path, const std::vector<float>& params, const Normalization& norm,
            const nlohmann::json& meta) const override {
    save_set_model(path, {config_, norm, params}, meta);
  }

 private:
  SetConfig config_;
  SetLayout layout_;
  std::vector<SetCache<float>> caches_;
};

}  // namespace

TrainResult train_set(const Dataset& data, const TrainConfig& config, const std::string& out_path,
                      const ProgressCallback& progress) {
  return train_model_of<SetTrainable>("set", config.set, data, config, out_path, progress);
}

}  // namespace set
