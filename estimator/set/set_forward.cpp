#include "estimator/set/set_forward.h"

#include <limits>

namespace set {

template <typename T>
T set_forward(const SetConfig& c, const SetLayout& L, const T* P, const SetBatch<T>& batch, double dropout_p,
              uint64_t dropout_seed, SetCache<T>& cache) {
  const int B = batch.sequences, n = batch.steps, T2 = 2 * n, N = B * T2;
  const int d = c.d_model, hd = c.head_dim(), H = c.heads;
  const T scale = T(1) / std::sqrt(T(hd));
  cache.dropout = dropout_p > 0;
  Rng rng(dropout_seed);

  // Token embeddings, the step embedding added to both tokens of a step.   (B n, d) each
  Eigen::Map<const RowMat<T>> obs(batch.obs, B * n, c.obs_dim), priv(batch.priv, B * n, c.priv_dim);
  RowMat<T> eo, ep;
  linear_forward(obs, P + L.obs_w, P + L.obs_b, d, eo);
  linear_forward(priv, P + L.priv_w, P + L.priv_b, d, ep);
  ConstWeight<T> step(P + L.step, c.context, d);
  RowMat<T> x0(N, d);  // (B, 2n, d)
  for (int b = 0; b < B; ++b)
    for (int t = 0; t < n; ++t) {
      x0.row(b * T2 + 2 * t) = eo.row(b * n + t) + step.row(t);
      x0.row(b * T2 + 2 * t + 1) = ep.row(b * n + t) + step.row(t);
    }
  RowMat<T> x;
  layer_norm_forward(x0, P + L.eln_g, P + L.eln_b, cache.eln, x);
  if (cache.dropout) {
    dropout_mask(N, d, dropout_p, rng, cache.embed_mask);
    x.array() *= cache.embed_mask.array();
  }

  cache.blocks.resize(c.blocks);
  for (int l = 0; l < c.blocks; ++l) {
    const SetLayout::Block& k = L.blocks[l];
    SetBlockCache<T>& bc = cache.blocks[l];
    bc.x_in = x;
    // Causal self-attention.
    layer_norm_forward(x, P + k.ln1_g, P + k.ln1_b, bc.ln1, bc.a);
    linear_forward(bc.a, P + k.qkv_w, P + k.qkv_b, 3 * d, bc.qkv);  // (N, 3d)
    bc.att.resize(B * H * T2, T2);
    bc.y.resize(N, d);
    if (cache.dropout) dropout_mask(B * H * T2, T2, dropout_p, rng, bc.att_mask);
    RowMat<T> s(T2, T2);
    for (int b = 0; b < B; ++b)
      for (int h = 0; h < H; ++h) {
        auto q = bc.qkv.block(b * T2, h * hd, T2, hd);
        auto kk = bc.qkv.block(b * T2, d + h * hd, T2, hd);
        auto v = bc.qkv.block(b * T2, 2 * d + h * hd, T2, hd);
        s.noalias() = q * kk.transpose();
        auto p = bc.att.block((b * H + h) * T2, 0, T2, T2);
        for (int i = 0; i < T2; ++i) {  // softmax over j <= i; the future is masked out
          T mx = -std::numeric_limits<T>::infinity();
          for (int j = 0; j <= i; ++j) mx = std::max(mx, s(i, j) * scale);
          T sum = 0;
          for (int j = 0; j <= i; ++j) sum += (p(i, j) = std::exp(s(i, j) * scale - mx));
          for (int j = 0; j <= i; ++j) p(i, j) /= sum;
          for (int j = i + 1; j < T2; ++j) p(i, j) = 0;
        }
        if (cache.dropout) {
          RowMat<T> pd = p.array() * bc.att_mask.block((b * H + h) * T2, 0, T2, T2).array();
          bc.y.block(b * T2, h * hd, T2, hd).noalias() = pd * v;
        } else {
          bc.y.block(b * T2, h * hd, T2, hd).noalias() = p * v;
        }
      }
    RowMat<T> o;
    linear_forward(bc.y, P + k.proj_w, P + k.proj_b, d, o);
    if (cache.dropout) {
      dropout_mask(N, d, dropout_p, rng, bc.proj_mask);
      o.array() *= bc.proj_mask.array();
    }
    bc.x_mid = x + o;
    // MLP.
    layer_norm_forward(bc.x_mid, P + k.ln2_g, P + k.ln2_b, bc.ln2, bc.m);
    linear_forward(bc.m, P + k.fc_w, P + k.fc_b, 4 * d, bc.fc);  // (N, 4d)
    gelu_forward(bc.fc, bc.th, bc.act);
    linear_forward(bc.act, P + k.mproj_w, P + k.mproj_b, d, o);
    if (cache.dropout) {
      dropout_mask(N, d, dropout_p, rng, bc.mlp_mask);
      o.array() *= bc.mlp_mask.array();
    }
    x = bc.x_mid + o;
  }
  cache.x_out = std::move(x);

  // Read o'_t from the output at the o_t token.   (B n, d) -> (B n, priv_dim)
  RowMat<T> xo(B * n, d);
  for (int r = 0; r < B * n; ++r) xo.row(r) = cache.x_out.row((r / n) * T2 + 2 * (r % n));
  layer_norm_forward(xo, P + L.lnf_g, P + L.lnf_b, cache.lnf, cache.f);
  linear_forward(cache.f, P + L.head_w, P + L.head_b, c.priv_dim, cache.pred);
  if (!batch.target) return T(0);
  Eigen::Map<const RowMat<T>> target(batch.target, B * n, c.priv_dim);
  return (cache.pred - target).squaredNorm();
}

template float set_forward<float>(const SetConfig&, const SetLayout&, const float*, const SetBatch<float>&, double,
                                  uint64_t, SetCache<float>&);
template double set_forward<double>(const SetConfig&, const SetLayout&, const double*, const SetBatch<double>&,
                                    double, uint64_t, SetCache<double>&);

}  // namespace set
