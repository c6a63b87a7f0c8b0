#pragma once
// SET's training forward pass over a batch of windows, keeping what the backward pass needs.
// Templated on the scalar: float for training, double for the gradient check.
//
// Per window of n steps (n <= H): tokens (o_1, o'_1, ..., o_n, o'_n), T = 2n rows.
//   x0  = [W_o o_t + b_o | W_p o'_t + b_p] + E_step[t]     (T, d)   t = position in the window
//   x   = dropout(LayerNorm(x0))
//   x  += dropout(Attn(LN_1(x)))   x += dropout(MLP(LN_2(x)))  for each block (causal over T)
//   ô'_t = W_head LN_f(x[o_t token]) + b_head               (n, priv_dim)
// set_forward.cpp computes it in these pieces (embedding, causal_self_attention, mlp, block, head),
// set_backward.cpp in their reverse; the ops are set_ops.h's, shared with the per-tick inference.
// Departure from the paper (docs/estimators.md): E_step is indexed by the position inside the window
// (0..H-1), not by the episode timestep that the paper's Alg. 1 samples; an estimator has no
// meaningful episode start. GELU is the tanh approximation (GPT-2), LayerNorm eps 1e-5.
#include <cstdint>
#include <vector>

#include "estimator/set/set_config.h"
#include "estimator/set/set_model.h"
#include "estimator/set/set_ops.h"

namespace set {

template <typename T>
struct SetBatch {
  int sequences = 0;          // B
  int steps = 0;              // n, 1..H
  const T* obs = nullptr;     // (B, n, obs_dim), normalized
  const T* priv = nullptr;    // (B, n, priv_dim), the normalized o' tokens fed in
  const T* target = nullptr;  // (B, n, priv_dim), normalized; may be null (no loss)
};

template <typename T>
struct SetBlockCache {
  RowMat<T> x_in;        // (N, d) residual stream into the block, N = B * 2n
  LayerNormCache<T> ln1;
  RowMat<T> a;           // (N, d) LN_1 output
  RowMat<T> qkv;         // (N, 3d)
  RowMat<T> att;         // (B * heads * 2n, 2n) softmax probabilities, before dropout
  RowMat<T> att_mask;    // same shape; empty without dropout
  RowMat<T> y;           // (N, d) attention output, heads side by side
  RowMat<T> proj_mask;   // (N, d)
  RowMat<T> x_mid;       // (N, d) stream after the attention residual
  LayerNormCache<T> ln2;
  RowMat<T> m;           // (N, d) LN_2 output
  RowMat<T> fc;          // (N, 4d) before GELU
  RowMat<T> th;          // (N, 4d) tanh inside the GELU, for the backward pass
  RowMat<T> act;         // (N, 4d) after GELU
  RowMat<T> mlp_mask;    // (N, d)
};

template <typename T>
struct SetCache {
  bool dropout = false;
  LayerNormCache<T> eln;
  RowMat<T> embed_mask;  // (N, d)
  std::vector<SetBlockCache<T>> blocks;
  RowMat<T> x_out;       // (N, d) after the last block
  LayerNormCache<T> lnf;
  RowMat<T> f;           // (B n, d) LN_f at the o tokens
  RowMat<T> pred;        // (B n, priv_dim) predicted o', normalized
};

// Returns the sum of squared errors over all B n priv_dim targets (0 without targets).
// dropout_p = 0 turns dropout off; the masks are drawn from dropout_seed, so a call is deterministic.
template <typename T>
T set_forward(const SetConfig& config, const SetLayout& layout, const T* params, const SetBatch<T>& batch,
              double dropout_p, uint64_t dropout_seed, SetCache<T>& cache);

// Accumulates into grad (layout.params.total()) the gradient of loss_scale * (sum of squared errors).
template <typename T>
void set_backward(const SetConfig& config, const SetLayout& layout, const T* params, const SetBatch<T>& batch,
                  const SetCache<T>& cache, T loss_scale, T* grad);

// The backward pass from a given gradient of the predictions, dpred (B n, priv_dim) = d loss / d pred:
// accumulates into grad, and when d_priv is given, sets it to d loss / d batch.priv (B n, priv_dim),
// the gradient at the fed-in o' tokens (embed_priv's weight^T times the gradient at their embeddings).
template <typename T>
void set_backward_from_predictions(const SetConfig& config, const SetLayout& layout, const T* params,
                                   const SetBatch<T>& batch, const SetCache<T>& cache, const RowMat<T>& dpred, T* grad,
                                   RowMat<T>* d_priv);

}  // namespace set
