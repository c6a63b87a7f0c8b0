#pragma once
// Linear layers of the training passes (SET and the MLP): y = x W^T + b, W (out, in) and b (out)
// in the flat parameter buffer, PyTorch's layout. The products are kernels::gemm's (float: AVX2
// where the CPU has it; double, for the gradient check: the portable loop).
#include <vector>

#include "estimator/nn/kernels.h"
#include "estimator/nn/tensor.h"

namespace set {

// y (rows, out) = x (rows, in) W^T + b.
template <typename T, typename X>
void linear_forward(const Eigen::MatrixBase<X>& x, const T* w, const T* b, int out, RowMat<T>& y) {
  static_assert(X::IsRowMajor, "linear_forward reads x by rows");
  const int rows = static_cast<int>(x.rows()), in = static_cast<int>(x.cols());
  thread_local std::vector<T> wt;  // W^T (in, out): gemm reads B by rows
  wt.resize(static_cast<size_t>(in) * out);
  kernels::transpose(w, out, in, in, wt.data());
  y.resize(rows, out);
  kernels::gemm(rows, out, in, x.derived().data(), x.derived().outerStride(), 1, wt.data(), out, b, false, y.data(),
                out);
}

// dW += dy^T x, db += column sums of dy; dx = dy W when dx is given.
template <typename T, typename X>
void linear_backward(const RowMat<T>& dy, const Eigen::MatrixBase<X>& x, const T* w, T* dw, T* db, RowMat<T>* dx) {
  static_assert(X::IsRowMajor, "linear_backward reads x by rows");
  const int rows = static_cast<int>(dy.rows()), out = static_cast<int>(dy.cols()), in = static_cast<int>(x.cols());
  Eigen::Map<Vec<T>>(db, out) += dy.colwise().sum().transpose();
  kernels::gemm(out, in, rows, dy.data(), 1, out, x.derived().data(), x.derived().outerStride(), nullptr, true, dw, in);
  if (dx) {
    dx->resize(rows, in);
    kernels::gemm(rows, in, out, dy.data(), out, 1, w, in, nullptr, false, dx->data(), in);
  }
}

}  // namespace set
