#pragma once
// Linear layers of the training passes (SET and the MLP): y = x W^T + b, W (out, in) and b (out)
// in the flat parameter buffer, PyTorch's layout.
#include "estimator/set/tensor.h"

namespace set {

// y (rows, out) = x (rows, in) W^T + b.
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

}  // namespace set
