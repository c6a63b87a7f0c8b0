#pragma once
// The MLP baseline's parameters (flat buffer, named views), its training forward/backward pass
// (templated on the scalar, checked against finite differences) and its weight file.
//   x = [o_{t-k+1}, ..., o_t] (k obs_dim)  ->  (Linear, ReLU, dropout) x layers  ->  Linear -> o'_t
#include <cstdint>
#include <filesystem>
#include <vector>

#include "estimator/dataset.h"
#include "estimator/mlp/mlp_config.h"
#include "estimator/nn/params.h"
#include "estimator/nn/dropout.h"
#include "estimator/nn/linear.h"

namespace set {

struct MlpLayout {
  std::vector<size_t> w, b;  // hidden layers: w[i] (width, in_i), b[i] (width)
  size_t head_w = 0, head_b = 0;
  ParamList params;
};
MlpLayout make_mlp_layout(const MlpConfig& config);
// He initialization for the ReLU layers, N(0, 1/width) for the head, zero biases.
std::vector<float> init_mlp_params(const MlpConfig& config, uint64_t seed);

template <typename T>
struct MlpCache {
  std::vector<RowMat<T>> pre;   // (B, width) before ReLU, per layer
  std::vector<RowMat<T>> act;   // (B, width) after ReLU and dropout, per layer
  std::vector<RowMat<T>> mask;  // dropout scale, per layer; empty without dropout
  RowMat<T> pred;               // (B, priv_dim)
};

// input (B, k obs_dim), target (B, priv_dim) or null. Returns the sum of squared errors.
template <typename T>
T mlp_forward(const MlpConfig& config, const MlpLayout& layout, const T* params, int batch, const T* input,
              const T* target, double dropout_p, uint64_t dropout_seed, MlpCache<T>& cache);
// Accumulates loss_scale * d(sum of squared errors)/d(params) into grad.
template <typename T>
void mlp_backward(const MlpConfig& config, const MlpLayout& layout, const T* params, int batch, const T* input,
                  const T* target, const MlpCache<T>& cache, T loss_scale, T* grad);

struct MlpModelFile {
  MlpConfig config;
  Normalization normalization;
  std::vector<float> params;
};
void save_mlp_model(const std::filesystem::path& file, const MlpModelFile& model, const nlohmann::json& training = nullptr);
// Throws FormatError naming the file.
MlpModelFile load_mlp_model(const std::filesystem::path& file);

}  // namespace set
