// SET's hand-derived backward pass, the forward pass of set_forward.cpp read bottom to top.
#include "estimator/set/set_forward.h"

namespace set {

template <typename T>
void set_backward(const SetConfig& c, const SetLayout& L, const T* P, const SetBatch<T>& batch,
                  const SetCache<T>& cache, T loss_scale, T* G) {
  const int B = batch.sequences, n = batch.steps, T2 = 2 * n, N = B * T2;
  const int d = c.d_model, hd = c.head_dim(), H = c.heads;
  const T scale = T(1) / std::sqrt(T(hd));

  // Loss: loss_scale * sum (pred - target)^2.   (B n, priv_dim)
  Eigen::Map<const RowMat<T>> target(batch.target, B * n, c.priv_dim);
  RowMat<T> dpred = T(2) * loss_scale * (cache.pred - target);
  RowMat<T> df, dxo;
  linear_backward(dpred, cache.f, P + L.head_w, G + L.head_w, G + L.head_b, &df);
  layer_norm_backward(df, cache.lnf, P + L.lnf_g, G + L.lnf_g, G + L.lnf_b, dxo);
  RowMat<T> dx = RowMat<T>::Zero(N, d);  // only the o tokens are read out
  for (int r = 0; r < B * n; ++r) dx.row((r / n) * T2 + 2 * (r % n)) = dxo.row(r);

  RowMat<T> dtmp, dln, dy, dqkv, dact;
  for (int l = c.blocks - 1; l >= 0; --l) {
    const SetLayout::Block& k = L.blocks[l];
    const SetBlockCache<T>& bc = cache.blocks[l];
    // MLP: x = x_mid + drop(W_mp gelu(W_fc LN_2(x_mid) + b_fc) + b_mp)
    RowMat<T> dmo = cache.dropout ? RowMat<T>(dx.array() * bc.mlp_mask.array()) : dx;
    linear_backward(dmo, bc.act, P + k.mproj_w, G + k.mproj_w, G + k.mproj_b, &dact);
    gelu_backward(bc.fc, bc.th, dact);
    linear_backward(dact, bc.m, P + k.fc_w, G + k.fc_w, G + k.fc_b, &dtmp);
    layer_norm_backward(dtmp, bc.ln2, P + k.ln2_g, G + k.ln2_g, G + k.ln2_b, dln);
    dx += dln;  // now d(x_mid)
    // Attention: x_mid = x_in + drop(W_proj Attn(LN_1(x_in)) + b_proj)
    RowMat<T> dproj = cache.dropout ? RowMat<T>(dx.array() * bc.proj_mask.array()) : dx;
    linear_backward(dproj, bc.y, P + k.proj_w, G + k.proj_w, G + k.proj_b, &dy);
    dqkv.setZero(N, 3 * d);
    RowMat<T> dp(T2, T2), pd(T2, T2);
    for (int b = 0; b < B; ++b)
      for (int h = 0; h < H; ++h) {
        auto q = bc.qkv.block(b * T2, h * hd, T2, hd);
        auto kk = bc.qkv.block(b * T2, d + h * hd, T2, hd);
        auto v = bc.qkv.block(b * T2, 2 * d + h * hd, T2, hd);
        auto p = bc.att.block((b * H + h) * T2, 0, T2, T2);
        auto dyh = dy.block(b * T2, h * hd, T2, hd);
        if (cache.dropout) pd = p.array() * bc.att_mask.block((b * H + h) * T2, 0, T2, T2).array();
        else pd = p;
        dqkv.block(b * T2, 2 * d + h * hd, T2, hd).noalias() = pd.transpose() * dyh;  // dV
        dp.noalias() = dyh * v.transpose();
        if (cache.dropout) dp.array() *= bc.att_mask.block((b * H + h) * T2, 0, T2, T2).array();
        // Softmax: dS_ij = P_ij (dP_ij - sum_k P_ik dP_ik); the masked P_ij = 0 give dS_ij = 0.
        Vec<T> row_dot = (p.array() * dp.array()).rowwise().sum();
        RowMat<T> ds = (p.array() * (dp.array().colwise() - row_dot.array())) * scale;
        dqkv.block(b * T2, h * hd, T2, hd).noalias() = ds * kk;                       // dQ
        dqkv.block(b * T2, d + h * hd, T2, hd).noalias() = ds.transpose() * q;        // dK
      }
    linear_backward(dqkv, bc.a, P + k.qkv_w, G + k.qkv_w, G + k.qkv_b, &dtmp);
    layer_norm_backward(dtmp, bc.ln1, P + k.ln1_g, G + k.ln1_g, G + k.ln1_b, dln);
    dx += dln;  // now d(x_in)
  }

  // Embeddings: x = drop(LN(x0)), x0 rows = token embedding + step embedding.
  if (cache.dropout) dx.array() *= cache.embed_mask.array();
  RowMat<T> dx0;
  layer_norm_backward(dx, cache.eln, P + L.eln_g, G + L.eln_g, G + L.eln_b, dx0);
  RowMat<T> deo(B * n, d), dep(B * n, d);
  Eigen::Map<RowMat<T>> dstep(G + L.step, c.context, d);
  for (int b = 0; b < B; ++b)
    for (int t = 0; t < n; ++t) {
      deo.row(b * n + t) = dx0.row(b * T2 + 2 * t);
      dep.row(b * n + t) = dx0.row(b * T2 + 2 * t + 1);
      dstep.row(t) += deo.row(b * n + t) + dep.row(b * n + t);
    }
  Eigen::Map<const RowMat<T>> obs(batch.obs, B * n, c.obs_dim), priv(batch.priv, B * n, c.priv_dim);
  linear_backward<T>(deo, obs, P + L.obs_w, G + L.obs_w, G + L.obs_b, nullptr);
  linear_backward<T>(dep, priv, P + L.priv_w, G + L.priv_w, G + L.priv_b, nullptr);
}

template void set_backward<float>(const SetConfig&, const SetLayout&, const float*, const SetBatch<float>&,
                                  const SetCache<float>&, float, float*);
template void set_backward<double>(const SetConfig&, const SetLayout&, const double*, const SetBatch<double>&,
                                   const SetCache<double>&, double, double*);

}  // namespace set
