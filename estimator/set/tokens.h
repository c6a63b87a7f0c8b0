#pragma once
// SET's token layout. A window of n steps is the sequence (o_1, o'_1, ..., o_n, o'_n): 2n tokens,
// step t's o token at row 2t and its o' token at row 2t + 1 (t from 0). Both tokens of a step get
// the step embedding E_step[t] (t = position in the window), and ô'_t is read out at the o_t token.
// Training, its backward pass and the per-tick inference all place tokens through these functions.
namespace set {

constexpr int obs_token(int t) { return 2 * t; }
constexpr int priv_token(int t) { return 2 * t + 1; }
// Without fed-back o' (SetConfig::feedback false) a window is (o_1, ..., o_n): step t's o token at row t.
constexpr int obs_token(int t, bool feedback) { return feedback ? obs_token(t) : t; }

// x (n, d) <- eo[t] + E_step[t]: the window's tokens without fed-back o'.
template <typename T>
inline void obs_only_tokens(const T* eo, const T* step, int n, int d, T* x) {
  for (long e = 0; e < static_cast<long>(n) * d; ++e) x[e] = eo[e] + step[e];
}

// x (2n, d) <- the window's tokens from the embeddings eo (n, d) of o and ep (n, d) of o', and
// E_step (H, d): x[obs_token(t)] = eo[t] + E_step[t] for t < n, x[priv_token(t)] = ep[t] + E_step[t]
// for t < n_priv (the per-tick window leaves out its last, not yet estimated, o' token).
template <typename T>
inline void interleave_tokens(const T* eo, const T* ep, const T* step, int n, int n_priv, int d, T* x) {
  for (int t = 0; t < n; ++t)
    for (int e = 0; e < d; ++e) {
      const long at = static_cast<long>(t) * d + e;
      x[static_cast<long>(obs_token(t)) * d + e] = eo[at] + step[at];
      if (t < n_priv) x[static_cast<long>(priv_token(t)) * d + e] = ep[at] + step[at];
    }
}

// The backward pass of interleave_tokens (n_priv = n): deo (n, d), dep (n, d) <- the gradient
// dx (2n, d) at the o and o' tokens; dstep (H, d) += both.
template <typename T>
inline void split_tokens(const T* dx, int n, int d, T* deo, T* dep, T* dstep) {
  for (int t = 0; t < n; ++t)
    for (int e = 0; e < d; ++e) {
      const long at = static_cast<long>(t) * d + e;
      deo[at] = dx[static_cast<long>(obs_token(t)) * d + e];
      dep[at] = dx[static_cast<long>(priv_token(t)) * d + e];
      dstep[at] += deo[at] + dep[at];
    }
}

}  // namespace set
