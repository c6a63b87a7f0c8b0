// SET's hand-derived backward pass: the pieces of set_forward.cpp (head, blocks, embedding) read
// bottom to top, with the same names and shapes. B windows of n steps, N = B 2n token rows.
#include "estimator/set/set_forward.h"

namespace set {

namespace {

// Matrices every block's backward pass fills again: made at the first block, reused by the rest.
template <typename T>
struct BackwardScratch {
  RowMat<T> masked, d_act, d_m, d_ln;  // (B 2n, d), (B 2n, 4d), (B 2n, d), (B 2n, d)
  RowMat<T> d_y, d_qkv, d_a;           // (B 2n, d), (B 2n, 3d), (B 2n, d)
  RowMat<T> dp, pd, ds;                // (2n, 2n) of one window and head
  RowMat<T> vt;                        // (hd, 2n) V_h^T of one window and head
};

template <typename T>
struct Backward {
  const SetConfig& c;
  const SetLayout& L;
  const T* P;  // parameters
  T* G;        // their gradient, accumulated
  const SetCache<T>& cache;
  int B, n, tokens, N, d, hd;
  BackwardScratch<T>& s;
};

// dx, or dx times the dropout mask into scratch when dropout was on.
template <typename T>
const RowMat<T>& through_dropout(const Backward<T>& g, const RowMat<T>& dx, const RowMat<T>& mask, RowMat<T>& scratch) {
  if (!g.cache.dropout) return dx;
  scratch = (dx.array() * mask.array()).matrix();
  return scratch;
}

// Head: dpred (B n, priv_dim) -> dx (B 2n, d), nonzero only at the o tokens that are read out.
template <typename T>
void head_backward(const Backward<T>& g, const RowMat<T>& dpred, RowMat<T>& dx) {
  const SetLayout& L = g.L;
  RowMat<T> df, dxo;  // (B n, d)
  linear_backward(dpred, g.cache.f, g.P + L.head_w, g.G + L.head_w, g.G + L.head_b, &df);
  layer_norm_backward(df, g.cache.lnf, g.P + L.lnf_g, g.G + L.lnf_g, g.G + L.lnf_b, dxo);
  dx = RowMat<T>::Zero(g.N, g.d);
  for (int r = 0; r < g.B * g.n; ++r) dx.row((r / g.n) * g.tokens + obs_token(r % g.n, g.c.feedback)) = dxo.row(r);
}

// MLP: x = x_mid + dropout(W_mp gelu(W_fc LN_2(x_mid) + b_fc) + b_mp). dx (B 2n, d) += the MLP's
// share of d(x_mid).
template <typename T>
void mlp_backward(const Backward<T>& g, const SetLayout::Block& k, const SetBlockCache<T>& bc, RowMat<T>& dx) {
  BackwardScratch<T>& s = g.s;
  const RowMat<T>& dout = through_dropout(g, dx, bc.mlp_mask, s.masked);                       // (B 2n, d)
  linear_backward(dout, bc.act, g.P + k.mproj_w, g.G + k.mproj_w, g.G + k.mproj_b, &s.d_act);  // (B 2n, 4d)
  gelu_backward(bc.fc, bc.th, s.d_act);
  linear_backward(s.d_act, bc.m, g.P + k.fc_w, g.G + k.fc_w, g.G + k.fc_b, &s.d_m);
  layer_norm_backward(s.d_m, bc.ln2, g.P + k.ln2_g, g.G + k.ln2_g, g.G + k.ln2_b, s.d_ln);
  dx += s.d_ln;
}

// Causal self-attention: x_mid = x_in + dropout(W_proj Attn(LN_1(x_in)) + b_proj). dx (B 2n, d)
// += the attention's share of d(x_in).
template <typename T>
void attention_backward(const Backward<T>& g, const SetLayout::Block& k, const SetBlockCache<T>& bc, RowMat<T>& dx) {
  const int d = g.d, hd = g.hd, H = g.c.heads, T2 = g.tokens;
  const T scale = T(1) / std::sqrt(T(hd));
  BackwardScratch<T>& s = g.s;
  const RowMat<T>& dproj = through_dropout(g, dx, bc.proj_mask, s.masked);  // (B 2n, d)
  RowMat<T>&dy = s.d_y, &dqkv = s.d_qkv, &dp = s.dp, &pd = s.pd, &ds = s.ds, &vt = s.vt;
  linear_backward(dproj, bc.y, g.P + k.proj_w, g.G + k.proj_w, g.G + k.proj_b, &dy);
  dqkv.resize(g.N, 3 * d);   // (B 2n, 3d), every element written below
  dp.resize(T2, T2);         // (2n, 2n) of one window and head
  vt.resize(hd, T2);         // V_h^T (hd, 2n)
  const long d3 = 3 * d;
  for (int b = 0; b < g.B; ++b)
    for (int h = 0; h < H; ++h) {
      const long at = static_cast<long>(b) * T2 * d3 + h * hd;
      const T* q = bc.qkv.data() + at;  // (2n, hd) each, row stride 3d
      const T* kk = q + d;
      const T* v = q + 2 * d;
      T* dq = dqkv.data() + at;
      const auto p = bc.att.block((b * H + h) * T2, 0, T2, T2);
      const T* dyh = dy.data() + static_cast<long>(b) * T2 * d + h * hd;  // (2n, hd), row stride d
      const T* weights = p.data();
      if (g.cache.dropout) {
        pd = p.array() * bc.att_mask.block((b * H + h) * T2, 0, T2, T2).array();
        weights = pd.data();
      }
      kernels::gemm(T2, hd, T2, weights, 1, T2, dyh, d, nullptr, false, dq + 2 * d, d3);  // dV = P^T dy
      kernels::transpose(v, T2, hd, d3, vt.data());
      kernels::gemm(T2, T2, hd, dyh, d, 1, vt.data(), T2, nullptr, false, dp.data(), T2);  // dP = dy V^T
      if (g.cache.dropout) dp.array() *= bc.att_mask.block((b * H + h) * T2, 0, T2, T2).array();
      softmax_backward<T>(p, dp, ds);  // d(q k^T)
      ds *= scale;
      kernels::gemm(T2, hd, T2, ds.data(), T2, 1, kk, d3, nullptr, false, dq, d3);     // dQ = dS K
      kernels::gemm(T2, hd, T2, ds.data(), 1, T2, q, d3, nullptr, false, dq + d, d3);  // dK = dS^T Q
    }
  linear_backward(dqkv, bc.a, g.P + k.qkv_w, g.G + k.qkv_w, g.G + k.qkv_b, &s.d_a);
  layer_norm_backward(s.d_a, bc.ln1, g.P + k.ln1_g, g.G + k.ln1_g, g.G + k.ln1_b, s.d_ln);
  dx += s.d_ln;
}

// Embedding: x = dropout(LN_e(x0)), x0 the interleaved token embeddings plus E_step.
//   dx (B 2n, d) -> deo, dep (B n, d) -> the embeddings' gradients
template <typename T>
void embedding_backward(const Backward<T>& g, const SetBatch<T>& batch, RowMat<T>& dx, RowMat<T>* d_priv) {
  const SetLayout& L = g.L;
  if (g.cache.dropout) dx.array() *= g.cache.embed_mask.array();
  RowMat<T> dx0;  // (B 2n, d)
  layer_norm_backward(dx, g.cache.eln, g.P + L.eln_g, g.G + L.eln_g, g.G + L.eln_b, dx0);
  Eigen::Map<const RowMat<T>> obs(batch.obs, g.B * g.n, g.c.obs_dim);
  const long window = static_cast<long>(g.n) * g.d;
  if (!g.c.feedback) {  // x0 = eo + E_step per window
    for (int b = 0; b < g.B; ++b)
      for (long e = 0; e < window; ++e) g.G[L.step + e] += dx0.data()[b * window + e];
    linear_backward<T>(dx0, obs, g.P + L.obs_w, g.G + L.obs_w, g.G + L.obs_b, nullptr);
    if (d_priv) *d_priv = RowMat<T>::Zero(g.B * g.n, g.c.priv_dim);
    return;
  }
  RowMat<T> deo(g.B * g.n, g.d), dep(g.B * g.n, g.d);
  for (int b = 0; b < g.B; ++b)
    split_tokens(dx0.data() + 2 * b * window, g.n, g.d, deo.data() + b * window, dep.data() + b * window, g.G + L.step);
  Eigen::Map<const RowMat<T>> priv(batch.priv, g.B * g.n, g.c.priv_dim);
  linear_backward<T>(deo, obs, g.P + L.obs_w, g.G + L.obs_w, g.G + L.obs_b, nullptr);
  linear_backward<T>(dep, priv, g.P + L.priv_w, g.G + L.priv_w, g.G + L.priv_b, d_priv);
}

}  // namespace

template <typename T>
void set_backward_from_predictions(const SetConfig& c, const SetLayout& L, const T* P, const SetBatch<T>& batch,
                                   const SetCache<T>& cache, const RowMat<T>& dpred, T* G, RowMat<T>* d_priv) {
  const int B = batch.sequences, n = batch.steps;
  BackwardScratch<T> scratch;
  const int tokens = c.tokens_per_step() * n;
  const Backward<T> g{c, L, P, G, cache, B, n, tokens, B * tokens, c.d_model, c.head_dim(), scratch};
  RowMat<T> dx;  // (B 2n, d) gradient of the residual stream
  head_backward(g, dpred, dx);
  for (int l = c.blocks - 1; l >= 0; --l) {
    mlp_backward(g, L.blocks[l], cache.blocks[l], dx);        // now d(x_mid)
    attention_backward(g, L.blocks[l], cache.blocks[l], dx);  // now d(x_in)
  }
  embedding_backward(g, batch, dx, d_priv);
}

template <typename T>
void set_backward(const SetConfig& c, const SetLayout& L, const T* P, const SetBatch<T>& batch,
                  const SetCache<T>& cache, T loss_scale, T* G) {
  // Loss: loss_scale * sum (pred - target)^2.   (B n, priv_dim)
  Eigen::Map<const RowMat<T>> target(batch.target, batch.sequences * batch.steps, c.priv_dim);
  const RowMat<T> dpred = T(2) * loss_scale * (cache.pred - target);
  set_backward_from_predictions(c, L, P, batch, cache, dpred, G, static_cast<RowMat<T>*>(nullptr));
}

template void set_backward<float>(const SetConfig&, const SetLayout&, const float*, const SetBatch<float>&,
                                  const SetCache<float>&, float, float*);
template void set_backward<double>(const SetConfig&, const SetLayout&, const double*, const SetBatch<double>&,
                                   const SetCache<double>&, double, double*);
template void set_backward_from_predictions<float>(const SetConfig&, const SetLayout&, const float*,
                                                   const SetBatch<float>&, const SetCache<float>&,
                                                   const RowMat<float>&, float*, RowMat<float>*);
template void set_backward_from_predictions<double>(const SetConfig&, const SetLayout&, const double*,
                                                    const SetBatch<double>&, const SetCache<double>&,
                                                    const RowMat<double>&, double*, RowMat<double>*);

}  // namespace set
