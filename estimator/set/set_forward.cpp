// SET's training forward pass in the paper's pieces: embedding, causal self-attention, MLP, block,
// head. B windows of n steps, 2n tokens each, N = B 2n token rows in all (n tokens, N = B n,
// without fed-back o').
#include "estimator/set/set_forward.h"

namespace set {

namespace {

// What every piece reads: sizes, parameters, and the dropout stream (masks in the pass's order).
template <typename T>
struct Pass {
  const SetConfig& c;
  const SetLayout& L;
  const T* P;
  int B, n;                  // windows, steps per window
  int tokens, N;             // 2n per window, B 2n in all (n and B n without feedback)
  int d, hd;                 // d_model, head_dim
  double dropout_p;          // 0: no dropout
  Rng& rng;
};

// Embedding: x = dropout(LN_e(x0)), x0 the interleaved tokens W_o o_t + b_o and W_p o'_t + b_p,
// each plus E_step[t] (without feedback: W_o o_t + b_o + E_step[t] alone).
//   obs (B n, obs_dim), priv (B n, priv_dim) -> x (B 2n, d)
template <typename T>
void embedding(const Pass<T>& f, const SetBatch<T>& batch, SetCache<T>& cache, RowMat<T>& x) {
  const SetLayout& L = f.L;
  Eigen::Map<const RowMat<T>> obs(batch.obs, f.B * f.n, f.c.obs_dim);
  RowMat<T> eo, ep;  // (B n, d) each
  linear_forward(obs, f.P + L.obs_w, f.P + L.obs_b, f.d, eo);
  RowMat<T> x0(f.N, f.d);  // (B 2n, d)
  const long window = static_cast<long>(f.n) * f.d;
  if (f.c.feedback) {
    Eigen::Map<const RowMat<T>> priv(batch.priv, f.B * f.n, f.c.priv_dim);
    linear_forward(priv, f.P + L.priv_w, f.P + L.priv_b, f.d, ep);
    for (int b = 0; b < f.B; ++b)
      interleave_tokens(eo.data() + b * window, ep.data() + b * window, f.P + L.step, f.n, f.n, f.d,
                        x0.data() + 2 * b * window);
  } else {
    for (int b = 0; b < f.B; ++b)
      obs_only_tokens(eo.data() + b * window, f.P + L.step, f.n, f.d, x0.data() + b * window);
  }
  layer_norm_forward(x0, f.P + L.eln_g, f.P + L.eln_b, cache.eln, x);
  if (f.dropout_p > 0) apply_dropout(x, f.dropout_p, f.rng, cache.embed_mask);
}

// Causal self-attention: per window and head, y_h = dropout(softmax(q_h k_h^T / sqrt(hd))) v_h
// over the keys up to the query; heads side by side, then out = dropout(W_proj y + b_proj).
//   x (B 2n, d) -> a = LN_1(x) (B 2n, d), qkv (B 2n, 3d), att (B heads 2n, 2n), y (B 2n, d) -> out (B 2n, d)
template <typename T>
void causal_self_attention(const Pass<T>& f, const SetLayout::Block& k, const RowMat<T>& x, SetBlockCache<T>& bc,
                           RowMat<T>& out) {
  const int d = f.d, hd = f.hd, H = f.c.heads, T2 = f.tokens;
  layer_norm_forward(x, f.P + k.ln1_g, f.P + k.ln1_b, bc.ln1, bc.a);
  linear_forward(bc.a, f.P + k.qkv_w, f.P + k.qkv_b, 3 * d, bc.qkv);
  bc.att.resize(f.B * H * T2, T2);
  bc.y.resize(f.N, d);
  if (f.dropout_p > 0) dropout_mask(f.B * H * T2, T2, f.dropout_p, f.rng, bc.att_mask);
  const long d3 = 3 * d;
  RowMat<T> kt(hd, T2), pd;  // K_h^T (hd, 2n) of one window and head; P with dropout (2n, 2n)
  for (int b = 0; b < f.B; ++b)
    for (int h = 0; h < H; ++h) {
      const T* q = bc.qkv.data() + b * T2 * d3 + h * hd;  // (2n, hd) each, row stride 3d
      const T* kk = q + d;
      const T* v = q + 2 * d;
      T* p = bc.att.data() + static_cast<long>(b * H + h) * T2 * T2;  // (2n, 2n)
      causal_attention_weights(q, kk, d3, 0, T2, hd, kt.data(), p, T2);
      const T* weights = p;
      if (f.dropout_p > 0) {
        pd = Eigen::Map<const RowMat<T>>(p, T2, T2).array() * bc.att_mask.block((b * H + h) * T2, 0, T2, T2).array();
        weights = pd.data();
      }
      kernels::gemm(T2, hd, T2, weights, T2, 1, v, d3, nullptr, false,
                    bc.y.data() + static_cast<long>(b) * T2 * d + h * hd, d);
    }
  linear_forward(bc.y, f.P + k.proj_w, f.P + k.proj_b, d, out);
  if (f.dropout_p > 0) apply_dropout(out, f.dropout_p, f.rng, bc.proj_mask);
}

// MLP: out = dropout(W_mp gelu(W_fc LN_2(x) + b_fc) + b_mp).
//   x (B 2n, d) -> m (B 2n, d), fc and act (B 2n, 4d) -> out (B 2n, d)
template <typename T>
void mlp(const Pass<T>& f, const SetLayout::Block& k, const RowMat<T>& x, SetBlockCache<T>& bc, RowMat<T>& out) {
  layer_norm_forward(x, f.P + k.ln2_g, f.P + k.ln2_b, bc.ln2, bc.m);
  linear_forward(bc.m, f.P + k.fc_w, f.P + k.fc_b, 4 * f.d, bc.fc);
  gelu_forward(bc.fc, bc.th, bc.act);
  linear_forward(bc.act, f.P + k.mproj_w, f.P + k.mproj_b, f.d, out);
  if (f.dropout_p > 0) apply_dropout(out, f.dropout_p, f.rng, bc.mlp_mask);
}

// Block (GPT-2, pre-LN): x += Attn(x), then x += MLP(x).   x (B 2n, d) in place
template <typename T>
void block(const Pass<T>& f, const SetLayout::Block& k, RowMat<T>& x, SetBlockCache<T>& bc) {
  bc.x_in = x;
  RowMat<T> out;
  causal_self_attention(f, k, x, bc, out);
  bc.x_mid = x + out;
  mlp(f, k, bc.x_mid, bc, out);
  x = bc.x_mid + out;
}

// Head: ô'_t = W_head LN_f(x at the o_t token) + b_head.   x (B 2n, d) -> f (B n, d) -> pred (B n, priv_dim)
template <typename T>
void head(const Pass<T>& f, const RowMat<T>& x, SetCache<T>& cache) {
  RowMat<T> xo(f.B * f.n, f.d);  // (B n, d)
  for (int r = 0; r < f.B * f.n; ++r) xo.row(r) = x.row((r / f.n) * f.tokens + obs_token(r % f.n, f.c.feedback));
  layer_norm_forward(xo, f.P + f.L.lnf_g, f.P + f.L.lnf_b, cache.lnf, cache.f);
  linear_forward(cache.f, f.P + f.L.head_w, f.P + f.L.head_b, f.c.priv_dim, cache.pred);
}

}  // namespace

template <typename T>
T set_forward(const SetConfig& c, const SetLayout& L, const T* P, const SetBatch<T>& batch, double dropout_p,
              uint64_t dropout_seed, SetCache<T>& cache) {
  Rng rng(dropout_seed);
  const int B = batch.sequences, n = batch.steps;
  const int tokens = c.tokens_per_step() * n;
  const Pass<T> f{c, L, P, B, n, tokens, B * tokens, c.d_model, c.head_dim(), dropout_p, rng};
  cache.dropout = dropout_p > 0;
  RowMat<T> x;  // (B 2n, d) the residual stream
  embedding(f, batch, cache, x);
  cache.blocks.resize(c.blocks);
  for (int l = 0; l < c.blocks; ++l) block(f, L.blocks[l], x, cache.blocks[l]);
  cache.x_out = std::move(x);
  head(f, cache.x_out, cache);
  if (!batch.target) return T(0);
  Eigen::Map<const RowMat<T>> target(batch.target, B * n, c.priv_dim);
  return (cache.pred - target).squaredNorm();
}

template float set_forward<float>(const SetConfig&, const SetLayout&, const float*, const SetBatch<float>&, double,
                                  uint64_t, SetCache<float>&);
template double set_forward<double>(const SetConfig&, const SetLayout&, const double*, const SetBatch<double>&,
                                    double, uint64_t, SetCache<double>&);

}  // namespace set
