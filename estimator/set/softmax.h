#pragma once
// Softmax over one attention row, and its backward pass. The causal attention of query i passes
// only the scores of keys 0..i: the future is masked out by never being looked at.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "estimator/set/kernels.h"
#include "estimator/set/tensor.h"

namespace set {

// s (n) <- softmax(s) = exp(s_j - max s) / sum_k exp(s_k - max s), in place: the plain loop, run
// for double and where kernels.cpp has no AVX2 version.
template <typename T>
inline void softmax_portable(T* s, int n) {
  T mx = -std::numeric_limits<T>::infinity();
  for (int j = 0; j < n; ++j) mx = std::max(mx, s[j]);
  T sum = 0;
  for (int j = 0; j < n; ++j) sum += (s[j] = std::exp(s[j] - mx));
  for (int j = 0; j < n; ++j) s[j] /= sum;
}

// The one softmax: float through kernels::softmax (AVX2: its sum in 8 lanes), double plain.
template <typename T>
inline void softmax(T* s, int n) {
  if constexpr (std::is_same_v<T, float>)
    kernels::softmax(s, n);
  else
    softmax_portable(s, n);
}

// dS_ij = P_ij (dP_ij - sum_k P_ik dP_ik), P the softmax rows (2n, 2n); a masked P_ij = 0 gives 0.
// ds is the caller's, so that a loop over windows and heads reuses its storage.
template <typename T, typename P, typename D>
void softmax_backward(const Eigen::MatrixBase<P>& p, const Eigen::MatrixBase<D>& dp, RowMat<T>& ds) {
  const Vec<T> row_dot = (p.array() * dp.array()).rowwise().sum();
  ds = (p.array() * (dp.array().colwise() - row_dot.array())).matrix();
}

}  // namespace set
