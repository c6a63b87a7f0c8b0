#pragma once
// LayerNorm over a token's d values (PyTorch's nn.LayerNorm, eps 1e-5, biased variance):
//   y = (x - mean) / sqrt(var + eps) * g + b
// One implementation, layer_norm_row, for the per-tick inference (float, no allocation) and the
// training forward pass (float; double for the gradient check), plus the training backward pass.
#include <cmath>
#include <type_traits>

#include "estimator/nn/kernels.h"
#include "estimator/nn/op_constants.h"
#include "estimator/nn/tensor.h"

namespace set {

// y (d) = LayerNorm(x (d)) * g + b; y may alias x. xhat (d), when given, receives the normalized
// x, (x - mean) / sqrt(var + eps). Returns 1 / sqrt(var + eps). The plain loop; layer_norm_row
// runs it for double and where kernels.cpp has no AVX2 version.
template <typename T>
inline T layer_norm_row_portable(const T* x, const T* g, const T* b, int d, T* y, T* xhat) {
  T mean = 0;
  for (int i = 0; i < d; ++i) mean += x[i];
  mean /= d;
  T var = 0;
  for (int i = 0; i < d; ++i) var += (x[i] - mean) * (x[i] - mean);
  var /= d;
  const T rstd = T(1) / std::sqrt(var + T(kLayerNormEps));
  for (int i = 0; i < d; ++i) {
    const T h = (x[i] - mean) * rstd;
    if (xhat) xhat[i] = h;
    y[i] = h * g[i] + b[i];
  }
  return rstd;
}

// The one LayerNorm of a row: float through kernels::layer_norm_row (AVX2 where d is a multiple
// of 8, its sums in 8 lanes), double in the plain loop.
template <typename T>
inline T layer_norm_row(const T* x, const T* g, const T* b, int d, T* y, T* xhat = nullptr) {
  if constexpr (std::is_same_v<T, float>)
    return kernels::layer_norm_row(x, g, b, d, y, xhat);
  else
    return layer_norm_row_portable(x, g, b, d, y, xhat);
}

template <typename T>
struct LayerNormCache {
  RowMat<T> xhat;  // (rows, d) normalized input
  Vec<T> rstd;     // (rows) 1 / sqrt(var + eps)
};

// y = LayerNorm(x) * g + b row by row, x and y (rows, d); keeps x̂ and 1/σ for the backward pass.
template <typename T>
void layer_norm_forward(const RowMat<T>& x, const T* g, const T* b, LayerNormCache<T>& c, RowMat<T>& y) {
  const int n = static_cast<int>(x.rows()), d = static_cast<int>(x.cols());
  c.xhat.resize(n, d);
  c.rstd.resize(n);
  y.resize(n, d);
  for (int i = 0; i < n; ++i) c.rstd(i) = layer_norm_row(&x(i, 0), g, b, d, &y(i, 0), &c.xhat(i, 0));
}

// dx = LayerNorm'(dy), all (rows, d); dg, db (d) accumulated.
template <typename T>
void layer_norm_backward(const RowMat<T>& dy, const LayerNormCache<T>& c, const T* g, T* dg, T* db, RowMat<T>& dx) {
  const int n = static_cast<int>(dy.rows()), d = static_cast<int>(dy.cols());
  Eigen::Map<const Vec<T>> gain(g, d);
  Eigen::Map<Vec<T>>(dg, d) += (dy.array() * c.xhat.array()).colwise().sum().matrix().transpose();
  Eigen::Map<Vec<T>>(db, d) += dy.colwise().sum().transpose();
  dx.resize(n, d);
  Eigen::Array<T, 1, Eigen::Dynamic> dxhat(d);  // one row's, reused
  for (int i = 0; i < n; ++i) {
    dxhat = dy.row(i).array() * gain.transpose().array();
    T mean_dxhat = dxhat.mean();
    T mean_dxhat_xhat = (dxhat * c.xhat.row(i).array()).mean();
    dx.row(i) = c.rstd(i) * (dxhat - mean_dxhat - c.xhat.row(i).array() * mean_dxhat_xhat);
  }
}

}  // namespace set
