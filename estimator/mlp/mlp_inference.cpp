#include "estimator/mlp/mlp_inference.h"

#include <algorithm>

#include "estimator/nn/kernels.h"
#include "estimator/normalized_update.h"

namespace set {

MlpEstimator::MlpEstimator(const MlpModelFile& m, std::string name)
    : config_(m.config), norm_(m.normalization), name_(std::move(name)), params_(m.params) {
  config_.validate(name_);
  if (config_.obs_dim != kObsDim || config_.priv_dim != kPrivDim)
    throw FormatError(name_ + ": MLP has obs_dim " + std::to_string(config_.obs_dim) + " and priv_dim " +
                      std::to_string(config_.priv_dim) + ", the robot has " + std::to_string(kObsDim) + " and " +
                      std::to_string(kPrivDim));
  const MlpLayout L = make_mlp_layout(config_);
  if (params_.size() != L.params.total()) throw FormatError(name_ + ": MLP parameter count does not match its config");
  wt_.reserve(params_.size());
  auto transpose = [&](size_t offset, int out, int in) {  // wt_ reserved: the pointers stay valid
    return kernels::append_transposed(wt_, params_.data() + offset, out, in);
  };
  int in = config_.input_dim();
  for (int i = 0; i < config_.layers; ++i) {
    layer_wt_.push_back(transpose(L.w[i], config_.width, in));
    layer_b_.push_back(params_.data() + L.b[i]);
    in = config_.width;
  }
  head_wt_ = transpose(L.head_w, config_.priv_dim, config_.width);
  head_b_ = params_.data() + L.head_b;
  ring_.assign(static_cast<size_t>(config_.history) * config_.obs_dim, 0.f);
  input_.assign(config_.input_dim(), 0.f);
  h0_.assign(config_.width, 0.f);
  h1_.assign(config_.width, 0.f);
  obs_in_.assign(config_.obs_dim, 0.f);
  out_.assign(config_.priv_dim, 0.f);
}

std::unique_ptr<MlpEstimator> MlpEstimator::load(const std::filesystem::path& file, std::string name) {
  const MlpModelFile m = load_mlp_model(file);
  return naming_file(file, [&] { return std::make_unique<MlpEstimator>(m, std::move(name)); });
}

void MlpEstimator::update_normalized(const float* obs, float* priv_out) {
  const int k = config_.history, od = config_.obs_dim;
  newest_ = (newest_ + 1) % k;
  steps_ = std::min(steps_ + 1, k);
  std::copy(obs, obs + od, ring_.data() + static_cast<size_t>(newest_) * od);
  for (int s = 0; s < k; ++s) {  // slot s of the input: k - 1 - s ticks ago, clamped to the oldest present
    const int age = std::min(k - 1 - s, steps_ - 1);
    const int slot = (newest_ - age + k) % k;
    std::copy_n(ring_.data() + static_cast<size_t>(slot) * od, od, input_.data() + static_cast<size_t>(s) * od);
  }
  const float* x = input_.data();
  int in = config_.input_dim();
  float* h = h0_.data();
  for (int i = 0; i < config_.layers; ++i) {
    kernels::matmul_bias(x, 1, in, in, layer_wt_[i], config_.width, layer_b_[i], config_.width, h, config_.width);
    for (int j = 0; j < config_.width; ++j) h[j] = std::max(h[j], 0.f);
    x = h;
    h = (h == h0_.data()) ? h1_.data() : h0_.data();
    in = config_.width;
  }
  kernels::matmul_bias(x, 1, in, in, head_wt_, config_.priv_dim, head_b_, config_.priv_dim, priv_out, config_.priv_dim);
}

Privileged MlpEstimator::update(const Observation& o, const ImuExtension&) {
  return normalized_update(norm_, o, obs_in_, out_,
                           [this](const float* obs, float* priv) { update_normalized(obs, priv); });
}

}  // namespace set
