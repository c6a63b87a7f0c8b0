#pragma once
// The building blocks of SET and the MLP, one concept per header: each op has one implementation,
// shared by the training forward and backward passes and the per-tick inference.
//   tensor.h      RowMat, Vec, ConstWeight (row-major, one row per token)
//   linear.h      Linear forward and backward (training; inference: kernels::matmul_bias)
//   layer_norm.h  layer_norm_row, the one LayerNorm; its training forward and backward
//   gelu.h        the GELU formula; its training forward and backward (AVX2 kernel: kernels.cpp)
//   softmax.h     softmax over an attention row, the causal attention weights, the backward pass
//   op_constants.h  LayerNorm's eps and GELU's constants, for every version of those ops
//   dropout.h     inverted dropout masks
//   tokens.h      the (o, o') token layout and its interleaving
#include "estimator/nn/dropout.h"
#include "estimator/nn/gelu.h"
#include "estimator/nn/layer_norm.h"
#include "estimator/nn/linear.h"
#include "estimator/nn/softmax.h"
#include "estimator/nn/tensor.h"
#include "estimator/set/tokens.h"
