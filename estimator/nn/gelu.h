#pragma once
// GELU, tanh approximation (GPT-2's "gelu_new"; PyTorch nn.GELU(approximate="tanh")):
//   gelu(x) = 0.5 x (1 + tanh(u)),   u = sqrt(2 / pi) (x + 0.044715 x^3)
// One formula, gelu_tanh_arg and gelu_from_tanh, for scalars and Eigen arrays alike: the scalar
// gelu, the double training pass and the portable kernels. The AVX2 kernels (kernels_avx2.cpp)
// evaluate the same u with one FMA: training's as 0.5 x (1 + tanh(u)), tanh(u) = (1 - e) / (1 + e),
// the inference's as x / (1 + e), e = exp(-2u).
#include <cmath>
#include <type_traits>

#include "estimator/nn/kernels.h"
#include "estimator/nn/op_constants.h"
#include "estimator/nn/tensor.h"

namespace set {

// u = kGeluScale (x + kGeluCubic x^3), T the scalar of x (a scalar or an Eigen array).
template <typename T, typename X>
inline auto gelu_tanh_arg(const X& x) {
  return T(kGeluScale) * (x + T(kGeluCubic) * (x * x * x));
}
// 0.5 x (1 + th), th = tanh(u).
template <typename T, typename X, typename Th>
inline auto gelu_from_tanh(const X& x, const Th& th) {
  return T(0.5) * x * (T(1) + th);
}

template <typename T>
inline T gelu(T x) {
  return gelu_from_tanh<T>(x, std::tanh(gelu_tanh_arg<T>(x)));
}

// act = gelu(z) over a matrix, keeping th = tanh(u) for the backward pass: float through
// kernels::gelu_with_tanh (vectorized; the scalar std::tanh took a third of a training step),
// double exact for the gradient check.   z, th, act (rows, 4d)
template <typename T>
void gelu_forward(const RowMat<T>& z, RowMat<T>& th, RowMat<T>& act) {
  if constexpr (std::is_same_v<T, float>) {
    th.resize(z.rows(), z.cols());
    act.resize(z.rows(), z.cols());
    kernels::gelu_with_tanh(z.data(), th.data(), act.data(), z.size());
  } else {
    th = gelu_tanh_arg<T>(z.array()).tanh();
    act = gelu_from_tanh<T>(z.array(), th.array());
  }
}

// d *= gelu'(z), from z and the forward pass's th.
template <typename T>
void gelu_backward(const RowMat<T>& z, const RowMat<T>& th, RowMat<T>& d) {
  d.array() *= T(0.5) * (T(1) + th.array()) + T(0.5) * T(kGeluScale) * z.array() * (T(1) - th.array().square()) *
                                                   (T(1) + T(3 * kGeluCubic) * z.array().square());
}

}  // namespace set
