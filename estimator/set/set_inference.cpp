#include "estimator/set/set_inference.h"

#include <algorithm>
#include <cmath>

#include "estimator/nn/kernels.h"
#include "estimator/normalized_update.h"
#include "estimator/nn/layer_norm.h"
#include "estimator/nn/softmax.h"
#include "estimator/set/tokens.h"

namespace set {

SetEstimator::LinearT SetEstimator::transposed(size_t w_offset, size_t b_offset, int out, int in) {
  return {kernels::append_transposed(wt_, params_.data() + w_offset, out, in), params_.data() + b_offset};
}

SetEstimator::SetEstimator(const SetModelFile& model, std::string name)
    : config_(model.config), norm_(model.normalization), name_(std::move(name)), params_(model.params) {
  config_.validate(name_);
  const SetLayout L = make_set_layout(config_);
  if (params_.size() != L.params.total())
    throw FormatError(name_ + ": SET parameter count " + std::to_string(params_.size()) + " does not match its config");
  if (norm_.obs_mean.size() != static_cast<size_t>(config_.obs_dim) ||
      norm_.priv_mean.size() != static_cast<size_t>(config_.priv_dim))
    throw FormatError(name_ + ": normalization does not match the model's dims");
  if (config_.obs_dim != kObsDim || config_.priv_dim != kPrivDim)
    throw FormatError(name_ + ": model has obs_dim " + std::to_string(config_.obs_dim) + " and priv_dim " +
                      std::to_string(config_.priv_dim) + ", the robot has " + std::to_string(kObsDim) + " and " +
                      std::to_string(kPrivDim));
  const int d = config_.d_model, od = config_.obs_dim, pd = config_.priv_dim, H = config_.context;
  wt_.reserve(params_.size());  // every Linear weight, transposed once; never reallocated
  embed_obs_ = transposed(L.obs_w, L.obs_b, d, od);
  if (config_.feedback) embed_priv_ = transposed(L.priv_w, L.priv_b, d, pd);
  head_ = transposed(L.head_w, L.head_b, pd, d);
  blocks_.resize(config_.blocks);
  for (int l = 0; l < config_.blocks; ++l) {
    const auto& k = L.blocks[l];
    BlockT& b = blocks_[l];
    b.ln1_g = params_.data() + k.ln1_g;
    b.ln1_b = params_.data() + k.ln1_b;
    b.ln2_g = params_.data() + k.ln2_g;
    b.ln2_b = params_.data() + k.ln2_b;
    b.qkv = transposed(k.qkv_w, k.qkv_b, 3 * d, d);
    b.proj = transposed(k.proj_w, k.proj_b, d, d);
    b.fc = transposed(k.fc_w, k.fc_b, 4 * d, d);
    b.mproj = transposed(k.mproj_w, k.mproj_b, d, 4 * d);
  }
  step_ = params_.data() + L.step;
  eln_g_ = params_.data() + L.eln_g;
  eln_b_ = params_.data() + L.eln_b;
  lnf_g_ = params_.data() + L.lnf_g;
  lnf_b_ = params_.data() + L.lnf_b;

  const int T = 2 * H;
  obs_ring_.assign(static_cast<size_t>(H) * od, 0.f);
  priv_ring_.assign(static_cast<size_t>(H) * pd, 0.f);
  obs_win_.assign(static_cast<size_t>(H) * od, 0.f);
  priv_win_.assign(static_cast<size_t>(H) * pd, 0.f);
  eo_.assign(static_cast<size_t>(H) * d, 0.f);
  ep_.assign(static_cast<size_t>(H) * d, 0.f);
  x_.assign(static_cast<size_t>(T) * d, 0.f);
  a_.assign(static_cast<size_t>(T) * d, 0.f);
  qkv_.assign(static_cast<size_t>(T) * 3 * d, 0.f);
  y_.assign(static_cast<size_t>(T) * d, 0.f);
  tmp_.assign(static_cast<size_t>(T) * d, 0.f);
  hidden_.assign(static_cast<size_t>(T) * 4 * d, 0.f);
  scores_.assign(static_cast<size_t>(T) * T, 0.f);
  keys_t_.assign(static_cast<size_t>(config_.head_dim()) * T, 0.f);
  out_.assign(pd, 0.f);
  obs_in_.assign(od, 0.f);
  attention_.blocks = config_.blocks;
  attention_.heads = config_.heads;
  attention_.capacity = T;
  attention_.weights.assign(static_cast<size_t>(config_.blocks) * config_.heads * T, 0.f);
}

std::unique_ptr<SetEstimator> SetEstimator::load(const std::filesystem::path& file, std::string name) {
  const SetModelFile m = load_set_model(file);
  return naming_file(file, [&] { return std::make_unique<SetEstimator>(m, std::move(name)); });
}

void SetEstimator::reset() {
  newest_ = -1;
  steps_ = 0;
  attention_.tokens = 0;
  std::fill(attention_.weights.begin(), attention_.weights.end(), 0.f);
}

size_t SetEstimator::buffer_capacity() const {
  size_t n = 0;
  for (const auto* v : {&obs_ring_, &priv_ring_, &obs_win_, &priv_win_, &eo_, &ep_, &x_, &a_, &qkv_, &y_, &tmp_,
                        &hidden_, &scores_, &keys_t_, &out_, &obs_in_, &attention_.weights})
    n += v->capacity();
  return n;
}

// Causal attention of query rows first..T-1, row i over rows 0..i, per head h:
//   S = Q_h K_h^T / sqrt(hd), P = softmax of row i over 0..i (the rest 0), y_h = P V_h.
//   qkv_ (T, 3d) -> y_ rows first..T-1 (d), heads side by side; keep (heads, 2H), when given,
//   receives row T-1's weights
void SetEstimator::attention(int first, int T, float* keep) {
  const int d = config_.d_model, hd = config_.head_dim(), d3 = 3 * d, rows = T - first;
  for (int h = 0; h < config_.heads; ++h) {
    causal_attention_weights(&qkv_[h * hd], &qkv_[d + h * hd], d3, first, T, hd, keys_t_.data(), scores_.data(), T);
    kernels::gemm(rows, hd, T, scores_.data(), T, 1, &qkv_[2 * d + h * hd], d3, nullptr, false,
                  &y_[static_cast<size_t>(first) * d + h * hd], d);
    if (keep) {  // tokens after T (a window that is still filling) weigh 0
      const float* last = &scores_[static_cast<size_t>(rows - 1) * T];
      float* out = keep + static_cast<size_t>(h) * attention_.capacity;
      std::copy(last, last + T, out);
      std::fill(out + T, out + attention_.capacity, 0.f);
    }
  }
}

// The window's n steps, oldest first, from the rings.   obs_win_ (n, obs_dim), priv_win_ (n, priv_dim)
void SetEstimator::gather_window(int n) {
  const int od = config_.obs_dim, pd = config_.priv_dim, H = config_.context;
  const int oldest = (newest_ - n + 1 + H) % H;
  for (int s = 0; s < n; ++s) {
    const int slot = (oldest + s) % H;
    std::copy_n(obs_ring_.data() + static_cast<size_t>(slot) * od, od, obs_win_.data() + static_cast<size_t>(s) * od);
    if (config_.feedback)  // a model without feedback reads no o' tokens
      std::copy_n(priv_ring_.data() + static_cast<size_t>(slot) * pd, pd, priv_win_.data() + static_cast<size_t>(s) * pd);
  }
}

// Embedding: x = LN_e(interleaved tokens W_o o_s + b_o, W_p ô'_s + b_p, each plus E_step[s]),
// without the last step's ô' token (not estimated yet).   x_ (2n - 1, d)
void SetEstimator::embedding(int n) {
  const int d = config_.d_model, od = config_.obs_dim, pd = config_.priv_dim, T = window_tokens(n);
  kernels::matmul_bias(obs_win_.data(), n, od, od, embed_obs_.wt, d, embed_obs_.b, d, eo_.data(), d);  // (n, d)
  if (config_.feedback) {
    if (n > 1)
      kernels::matmul_bias(priv_win_.data(), n - 1, pd, pd, embed_priv_.wt, d, embed_priv_.b, d, ep_.data(), d);
    interleave_tokens(eo_.data(), ep_.data(), step_, n, n - 1, d, x_.data());
  } else {
    obs_only_tokens(eo_.data(), step_, n, d, x_.data());
  }
  for (int r = 0; r < T; ++r) layer_norm_row(&x_[static_cast<size_t>(r) * d], eln_g_, eln_b_, d, &x_[static_cast<size_t>(r) * d]);
}

// Block l (pre-LN): x += W_proj Attn(LN_1(x)) + b_proj, then x += W_mp gelu(W_fc LN_2(x) + b_fc) + b_mp,
// on rows first..T-1 of x_ (2n - 1, d): the last block computes only the row it reads out. Keys and
// values always come from every row.   a_ (T, d), qkv_ (T, 3d), y_ (T, d), hidden_ (T, 4d)
void SetEstimator::block(int l, int T) {
  const int d = config_.d_model;
  const BlockT& b = blocks_[l];
  const bool last = l + 1 == config_.blocks;
  const int first = last ? T - 1 : 0;
  const int rows = T - first;
  float* x = x_.data();
  for (int r = 0; r < T; ++r) layer_norm_row(x + static_cast<size_t>(r) * d, b.ln1_g, b.ln1_b, d, &a_[static_cast<size_t>(r) * d]);
  if (last) {  // keys and values for every row, the query for the last row only
    kernels::matmul_bias(a_.data(), T, d, d, b.qkv.wt + d, 3 * d, b.qkv.b + d, 2 * d, qkv_.data() + d, 3 * d);
    kernels::matmul_bias(&a_[static_cast<size_t>(first) * d], 1, d, d, b.qkv.wt, 3 * d, b.qkv.b, d,
                         &qkv_[static_cast<size_t>(first) * 3 * d], 3 * d);
  } else {
    kernels::matmul_bias(a_.data(), T, d, d, b.qkv.wt, 3 * d, b.qkv.b, 3 * d, qkv_.data(), 3 * d);
  }
  float* keep = attention_.weights.data() + static_cast<size_t>(l) * config_.heads * attention_.capacity;
  attention(first, T, keep);
  float* xr = x + static_cast<size_t>(first) * d;
  kernels::matmul_bias(&y_[static_cast<size_t>(first) * d], rows, d, d, b.proj.wt, d, b.proj.b, d, tmp_.data(), d);
  for (size_t e = 0; e < static_cast<size_t>(rows) * d; ++e) xr[e] += tmp_[e];
  // MLP
  for (int r = 0; r < rows; ++r) layer_norm_row(xr + static_cast<size_t>(r) * d, b.ln2_g, b.ln2_b, d, &a_[static_cast<size_t>(r) * d]);
  kernels::matmul_bias(a_.data(), rows, d, d, b.fc.wt, 4 * d, b.fc.b, 4 * d, hidden_.data(), 4 * d);
  kernels::gelu(hidden_.data(), rows * 4 * d);
  kernels::matmul_bias(hidden_.data(), rows, 4 * d, 4 * d, b.mproj.wt, d, b.mproj.b, d, tmp_.data(), d);
  for (size_t e = 0; e < static_cast<size_t>(rows) * d; ++e) xr[e] += tmp_[e];
}

// Head at the o_t token of the newest step (the last row): ô'_t = W_head LN_f(x) + b_head.
//   x_ row (d) -> priv_out (priv_dim)
void SetEstimator::head(int n, float* priv_out) {
  const int d = config_.d_model, pd = config_.priv_dim;
  layer_norm_row(x_.data() + static_cast<size_t>(obs_token(n - 1, config_.feedback)) * d, lnf_g_, lnf_b_, d, a_.data());
  kernels::matmul_bias(a_.data(), 1, d, d, head_.wt, pd, head_.b, pd, priv_out, pd);
}

void SetEstimator::update_normalized(const float* obs, float* priv_out) {
  const int od = config_.obs_dim, pd = config_.priv_dim, H = config_.context;
  newest_ = (newest_ + 1) % H;
  steps_ = std::min(steps_ + 1, H);
  std::copy(obs, obs + od, obs_ring_.data() + static_cast<size_t>(newest_) * od);
  const int n = steps_, T = window_tokens(n);  // tokens o_1, ô'_1, ..., o_n
  gather_window(n);
  embedding(n);
  for (int l = 0; l < config_.blocks; ++l) block(l, T);
  attention_.tokens = T;
  head(n, priv_out);
  std::copy(priv_out, priv_out + pd, priv_ring_.data() + static_cast<size_t>(newest_) * pd);  // fed back next tick
}

Privileged SetEstimator::update(const Observation& o, const ImuExtension&) {
  return normalized_update(norm_, o, obs_in_, out_,
                           [this](const float* obs, float* priv) { update_normalized(obs, priv); });
}

void SetEstimator::replace_last_feedback(const Privileged& truth) {
  if (newest_ < 0) return;
  const auto a = truth.as_array();
  for (int k = 0; k < kPrivDim; ++k)
    priv_ring_[static_cast<size_t>(newest_) * config_.priv_dim + k] = norm_.priv(k, a[k]);
}

}  // namespace set
