#pragma once
// Building blocks shared by SET's training forward and backward passes (and the MLP's):
// Linear, LayerNorm, GELU and dropout on row-major Eigen matrices, one row per token.
#include <cmath>
#include <cstdint>

#include <Eigen/Dense>

#include "common/random.h"

namespace set {

template <typename T>
using RowMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename T>
using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <typename T>
using ConstWeight = Eigen::Map<const RowMat<T>>;  // a Linear weight (out, in) in the flat buffer

constexpr double kLayerNormEps = 1e-5;  // PyTorch's default

// y = x W^T + b, W (out, in) at w, b (out) at b.
template <typename T, typename X>
void linear_forward(const Eigen::MatrixBase<X>& x, const T* w, const T* b, int out, RowMat<T>& y) {
  ConstWeight<T> W(w, out, x.cols());
  y.noalias() = x * W.transpose();
  y.rowwise() += Eigen::Map<const Vec<T>>(b, out).transpose();
}

// dW += dy^T x, db += column sums of dy; dx = dy W when dx is given.
template <typename T, typename X>
void linear_backward(const RowMat<T>& dy, const Eigen::MatrixBase<X>& x, const T* w, T* dw, T* db, RowMat<T>* dx) {
  const int out = static_cast<int>(dy.cols()), in = static_cast<int>(x.cols());
  Eigen::Map<RowMat<T>> dW(dw, out, in);
  dW.noalias() += dy.transpose() * x;
  Eigen::Map<Vec<T>>(db, out) += dy.colwise().sum().transpose();
  if (dx) dx->noalias() = dy * ConstWeight<T>(w, out, in);
}

template <typename T>
struct LayerNormCache {
  RowMat<T> xhat;  // (rows, d) normalized input
  Vec<T> rstd;     // (rows) 1 / sqrt(var + eps)
};

template <typename T, typename X>
void layer_norm_forward(const Eigen::MatrixBase<X>& x, const T* g, const T* b, LayerNormCache<T>& c, RowMat<T>& y) {
  const int n = static_cast<int>(x.rows()), d = static_cast<int>(x.cols());
  c.xhat.resize(n, d);
  c.rstd.resize(n);
  y.resize(n, d);
  Eigen::Map<const Vec<T>> gain(g, d), bias(b, d);
  for (int i = 0; i < n; ++i) {
    T mean = x.row(i).mean();
    T var = (x.row(i).array() - mean).square().mean();
    c.rstd(i) = T(1) / std::sqrt(var + T(kLayerNormEps));
    c.xhat.row(i) = (x.row(i).array() - mean) * c.rstd(i);
    y.row(i) = c.xhat.row(i).array() * gain.transpose().array() + bias.transpose().array();
  }
}

// dx = LayerNorm'(dy); dg, db accumulated.
template <typename T>
void layer_norm_backward(const RowMat<T>& dy, const LayerNormCache<T>& c, const T* g, T* dg, T* db, RowMat<T>& dx) {
  const int n = static_cast<int>(dy.rows()), d = static_cast<int>(dy.cols());
  Eigen::Map<const Vec<T>> gain(g, d);
  Eigen::Map<Vec<T>>(dg, d) += (dy.array() * c.xhat.array()).colwise().sum().matrix().transpose();
  Eigen::Map<Vec<T>>(db, d) += dy.colwise().sum().transpose();
  dx.resize(n, d);
  for (int i = 0; i < n; ++i) {
    auto dxhat = (dy.row(i).array() * gain.transpose().array()).eval();
    T mean_dxhat = dxhat.mean();
    T mean_dxhat_xhat = (dxhat * c.xhat.row(i).array()).mean();
    dx.row(i) = c.rstd(i) * (dxhat - mean_dxhat - c.xhat.row(i).array() * mean_dxhat_xhat);
  }
}

// GELU, tanh approximation (GPT-2's "gelu_new"; PyTorch nn.GELU(approximate="tanh")):
// gelu(x) = 0.5 x (1 + tanh(u)), u = kGeluScale (x + kGeluCubic x^3).
constexpr double kGeluScale = 0.7978845608028654;  // sqrt(2 / pi)
constexpr double kGeluCubic = 0.044715;
template <typename T>
inline T gelu(T x) {
  return T(0.5) * x * (T(1) + std::tanh(T(kGeluScale) * (x + T(kGeluCubic) * x * x * x)));
}
// GELU over a matrix, keeping th = tanh(u) for the backward pass. Eigen's array tanh is vectorized
// for float (the scalar std::tanh took a third of a training step); double stays exact for the
// gradient check.
template <typename T>
void gelu_forward(const RowMat<T>& z, RowMat<T>& th, RowMat<T>& act) {
  th = (T(kGeluScale) * (z.array() + T(kGeluCubic) * z.array().cube())).tanh();
  act = T(0.5) * z.array() * (T(1) + th.array());
}
// d *= gelu'(z), from z and the forward pass's th.
template <typename T>
void gelu_backward(const RowMat<T>& z, const RowMat<T>& th, RowMat<T>& d) {
  d.array() *= T(0.5) * (T(1) + th.array()) + T(0.5) * T(kGeluScale) * z.array() * (T(1) - th.array().square()) *
                                                   (T(1) + T(3 * kGeluCubic) * z.array().square());
}

// Inverted dropout mask: 0 with probability p, else 1 / (1 - p).
template <typename T>
void dropout_mask(int rows, int cols, double p, Rng& rng, RowMat<T>& mask) {
  mask.resize(rows, cols);
  const T keep = T(1.0 / (1.0 - p));
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) mask(i, j) = rng.uniform() < p ? T(0) : keep;
}

}  // namespace set
