#include "estimator/mlp/mlp_model.h"

#include <cmath>

namespace set {

MlpLayout make_mlp_layout(const MlpConfig& c) {
  MlpLayout L;
  int in = c.input_dim();
  for (int i = 0; i < c.layers; ++i) {
    const std::string n = "layers." + std::to_string(i) + ".";
    L.w.push_back(L.params.add(n + "weight", {c.width, in}, true));
    L.b.push_back(L.params.add(n + "bias", {c.width}, false));
    in = c.width;
  }
  L.head_w = L.params.add("head.weight", {c.priv_dim, c.width}, true);
  L.head_b = L.params.add("head.bias", {c.priv_dim}, false);
  return L;
}

std::vector<float> init_mlp_params(const MlpConfig& c, uint64_t seed) {
  MlpLayout L = make_mlp_layout(c);
  std::vector<float> w(L.params.total(), 0.f);
  Rng rng(derive_seed("mlp-init", seed, 0));
  for (const auto& t : L.params.tensors()) {
    if (t.name.ends_with(".bias")) continue;
    const double in = static_cast<double>(t.shape[1]);
    const double stdev = t.name == "head.weight" ? std::sqrt(1.0 / in) : std::sqrt(2.0 / in);
    for (size_t i = 0; i < t.count; ++i) w[t.offset + i] = static_cast<float>(stdev * rng.normal());
  }
  return w;
}

template <typename T>
T mlp_forward(const MlpConfig& c, const MlpLayout& L, const T* P, int B, const T* input, const T* target,
              double dropout_p, uint64_t dropout_seed, MlpCache<T>& cache) {
  Rng rng(dropout_seed);
  cache.pre.resize(c.layers);
  cache.act.resize(c.layers);
  cache.mask.resize(c.layers);
  Eigen::Map<const RowMat<T>> x(input, B, c.input_dim());
  for (int i = 0; i < c.layers; ++i) {
    if (i == 0) linear_forward(x, P + L.w[0], P + L.b[0], c.width, cache.pre[0]);
    else linear_forward(cache.act[i - 1], P + L.w[i], P + L.b[i], c.width, cache.pre[i]);
    cache.act[i] = cache.pre[i].cwiseMax(T(0));
    if (dropout_p > 0) {
      apply_dropout(cache.act[i], dropout_p, rng, cache.mask[i]);
    } else {
      cache.mask[i].resize(0, 0);
    }
  }
  linear_forward(cache.act.back(), P + L.head_w, P + L.head_b, c.priv_dim, cache.pred);
  if (!target) return T(0);
  return (cache.pred - Eigen::Map<const RowMat<T>>(target, B, c.priv_dim)).squaredNorm();
}

template <typename T>
void mlp_backward(const MlpConfig& c, const MlpLayout& L, const T* P, int B, const T* input, const T* target,
                  const MlpCache<T>& cache, T loss_scale, T* G) {
  RowMat<T> dy = T(2) * loss_scale * (cache.pred - Eigen::Map<const RowMat<T>>(target, B, c.priv_dim));
  RowMat<T> dx;
  linear_backward(dy, cache.act.back(), P + L.head_w, G + L.head_w, G + L.head_b, &dx);
  Eigen::Map<const RowMat<T>> x(input, B, c.input_dim());
  for (int i = c.layers - 1; i >= 0; --i) {
    if (cache.mask[i].size()) dx.array() *= cache.mask[i].array();
    dx.array() *= (cache.pre[i].array() > T(0)).template cast<T>();
    dy = std::move(dx);
    if (i > 0) linear_backward(dy, cache.act[i - 1], P + L.w[i], G + L.w[i], G + L.b[i], &dx);
    else linear_backward<T>(dy, x, P + L.w[0], G + L.w[0], G + L.b[0], nullptr);
  }
}

template float mlp_forward<float>(const MlpConfig&, const MlpLayout&, const float*, int, const float*, const float*,
                                  double, uint64_t, MlpCache<float>&);
template double mlp_forward<double>(const MlpConfig&, const MlpLayout&, const double*, int, const double*,
                                    const double*, double, uint64_t, MlpCache<double>&);
template void mlp_backward<float>(const MlpConfig&, const MlpLayout&, const float*, int, const float*, const float*,
                                  const MlpCache<float>&, float, float*);
template void mlp_backward<double>(const MlpConfig&, const MlpLayout&, const double*, int, const double*,
                                   const double*, const MlpCache<double>&, double, double*);

void save_mlp_model(const std::filesystem::path& file, const MlpModelFile& m, const nlohmann::json& training) {
  MlpLayout L = make_mlp_layout(m.config);
  if (m.params.size() != L.params.total())
    throw FormatError(file.string() + ": MLP parameter count does not match its config");
  write_model_file(file, L.params, m.params.data(), m.config.to_json(), m.normalization.to_json(), training);
}

MlpModelFile load_mlp_model(const std::filesystem::path& file) {
  return read_model_file<MlpModelFile>(file, make_mlp_layout);
}

}  // namespace set
