#pragma once
// The MLP baseline in the control loop: a ring of the last `history` normalized observations
// (the oldest present repeated before `history` ticks exist, as in training), preallocated
// buffers, nothing allocated per tick.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "estimator/estimator.h"
#include "estimator/mlp/mlp_model.h"

namespace set {

class MlpEstimator : public Estimator {
 public:
  explicit MlpEstimator(const MlpModelFile& model, std::string name = "mlp");
  static std::unique_ptr<MlpEstimator> load(const std::filesystem::path& file, std::string name = "mlp");

  void reset() override { steps_ = 0; }
  Privileged update(const Observation& o, const ImuExtension& imu) override;
  std::string_view name() const override { return name_; }
  // The same on normalized values (obs_dim in, priv_dim out).
  void update_normalized(const float* obs, float* priv_out);
  const MlpConfig& config() const { return config_; }

 private:
  MlpConfig config_;
  Normalization norm_;
  std::string name_;
  std::vector<float> params_, wt_;  // wt_: Linear weights transposed to (in, out)
  std::vector<const float*> layer_wt_, layer_b_;
  const float *head_wt_ = nullptr, *head_b_ = nullptr;
  std::vector<float> ring_, input_, h0_, h1_, obs_in_, out_;
  int newest_ = -1, steps_ = 0;
};

}  // namespace set
