#pragma once
// The MLP both PPO networks use: (Linear, ELU) per hidden layer, then a Linear head without an
// activation. Its tensors live in a shared flat parameter buffer (named views, see params.h);
// forward and backward are templated on the scalar (float to train, double for the gradient check).
//   x (B, in) -> [Linear -> ELU] x hidden.size() -> Linear -> y (B, out)
#include <string>
#include <vector>

#include "estimator/nn/params.h"
#include "estimator/nn/tensor.h"

namespace set {

struct EluMlp {
  std::vector<int> sizes;    // in, hidden..., out
  std::vector<size_t> w, b;  // per Linear: w (sizes[i+1], sizes[i]), b (sizes[i+1])
  int in() const { return sizes.front(); }
  int out() const { return sizes.back(); }
  int linears() const { return static_cast<int>(w.size()); }
};

// Appends the MLP's tensors ("<prefix>.layers.<i>.weight/bias", the last one the head) to list.
EluMlp add_elu_mlp(ParamList& list, const std::string& prefix, int in, const std::vector<int>& hidden, int out);

// The activations of one pass; sized on first use and reused while the batch size stays the same.
template <typename T>
struct EluMlpCache {
  std::vector<RowMat<T>> pre;  // (B, width) before ELU, per hidden layer
  std::vector<RowMat<T>> act;  // (B, width) after ELU
  RowMat<T> out;               // (B, out)
  RowMat<T> d_out, d_in;       // backward scratch
};

// cache.out = the MLP of x (B, in), row-major with row stride in.
template <typename T>
void elu_mlp_forward(const EluMlp& net, const T* params, int batch, const T* x, EluMlpCache<T>& cache);
// Accumulates d(loss)/d(params) into grad, given d(loss)/d(out) in cache.d_out (B, out).
template <typename T>
void elu_mlp_backward(const EluMlp& net, const T* params, int batch, const T* x, EluMlpCache<T>& cache, T* grad);

}  // namespace set
