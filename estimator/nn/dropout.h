#pragma once
// Inverted dropout (training only): each value kept with probability 1 - p and scaled by 1 / (1 - p).
#include "common/random.h"
#include "estimator/nn/tensor.h"

namespace set {

// mask (rows, cols): 0 with probability p, else 1 / (1 - p); drawn row by row from rng.
template <typename T>
void dropout_mask(int rows, int cols, double p, Rng& rng, RowMat<T>& mask) {
  mask.resize(rows, cols);
  const T keep = T(1.0 / (1.0 - p));
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) mask(i, j) = rng.uniform() < p ? T(0) : keep;
}

// x *= a fresh mask, drawn into mask (x's shape) for the backward pass.
template <typename T>
void apply_dropout(RowMat<T>& x, double p, Rng& rng, RowMat<T>& mask) {
  dropout_mask(static_cast<int>(x.rows()), static_cast<int>(x.cols()), p, rng, mask);
  x.array() *= mask.array();
}

}  // namespace set
