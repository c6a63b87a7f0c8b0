#pragma once
// Softmax over one attention row, the causal attention weights built on it, and its backward
// pass. The causal attention of query i passes only the scores of keys 0..i: the future is masked
// out by never being looked at.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "estimator/nn/kernels.h"
#include "estimator/nn/tensor.h"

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

// One head's causal attention weights for the query rows first..T-1 of a window of T tokens:
// P (T - first, T), row stride ldp, row i = softmax(q_i k_j / sqrt(hd) over keys j = 0..i), 0 after.
// q and k point at the head's columns of the (T, 3d) qkv rows (row stride ld); kt (hd, T) is
// scratch for K^T. The training pass (every row) and the per-tick inference (the last block: the
// last row) both take their weights from here.
template <typename T>
void causal_attention_weights(const T* q, const T* k, long ld, int first, int tokens, int hd, T* kt, T* p, long ldp) {
  const T scale = T(1) / std::sqrt(T(hd));
  kernels::transpose(k, tokens, hd, ld, kt);
  kernels::gemm(tokens - first, tokens, hd, q + first * ld, ld, 1, kt, tokens, nullptr, false, p, ldp);
  for (int i = first; i < tokens; ++i) {
    T* row = p + (i - first) * ldp;
    for (int j = 0; j <= i; ++j) row[j] *= scale;
    softmax(row, i + 1);
    for (int j = i + 1; j < tokens; ++j) row[j] = 0;
  }
}

// dS_ij = P_ij (dP_ij - sum_k P_ik dP_ik), P the softmax rows (2n, 2n); a masked P_ij = 0 gives 0.
// ds is the caller's, so that a loop over windows and heads reuses its storage.
template <typename T, typename P, typename D>
void softmax_backward(const Eigen::MatrixBase<P>& p, const Eigen::MatrixBase<D>& dp, RowMat<T>& ds) {
  const Vec<T> row_dot = (p.array() * dp.array()).rowwise().sum();
  ds = (p.array() * (dp.array().colwise() - row_dot.array())).matrix();
}

}  // namespace set
