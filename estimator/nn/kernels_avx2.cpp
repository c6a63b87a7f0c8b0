// kernels.h's AVX2 + FMA versions (kernels_avx2.h says why this file includes no library header
// but the intrinsics; op_constants.h includes nothing). Built with -mavx2 -mfma; called only where the CPU has both.
#include "estimator/nn/kernels_avx2.h"

#include <immintrin.h>

#include "estimator/nn/op_constants.h"

namespace set::kernels::avx2 {

namespace {

// Lanes 0..left-1 of 8 (all 8 when left >= 8).
inline __m256i tail_mask(long left) {
  return _mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(left < 8 ? left : 8)),
                            _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
}

// C rows i..i+R-1, columns j..j+8W-1 (W = 1 or 2 vectors of 8): R x W accumulators in registers
// (at most 6 x 2, with the two B vectors and one broadcast: 15 of the 16 ymm registers). Masked:
// one vector of the last 1..7 columns, loaded and stored under the lane mask.
template <int R, int W, bool Masked>
inline void tile(int k, const float* A, long a_row, long a_col, const float* B, long ldb, const float* bias,
                 bool accumulate, float* C, long ldc, __m256i mask) {
  static_assert(!Masked || W == 1);
  const auto load = [mask](const float* p) { return Masked ? _mm256_maskload_ps(p, mask) : _mm256_loadu_ps(p); };
  __m256 c[R][W];
#pragma GCC unroll 6
  for (int r = 0; r < R; ++r)
#pragma GCC unroll 2
    for (int w = 0; w < W; ++w)
      c[r][w] = accumulate ? load(C + r * ldc + 8 * w) : bias ? load(bias + 8 * w) : _mm256_setzero_ps();
  for (int p = 0; p < k; ++p) {
    const float* b = B + p * ldb;
    __m256 bv[W];
#pragma GCC unroll 2
    for (int w = 0; w < W; ++w) bv[w] = load(b + 8 * w);
    const float* a = A + p * a_col;
#pragma GCC unroll 6
    for (int r = 0; r < R; ++r) {
      const __m256 av = _mm256_broadcast_ss(a + r * a_row);
#pragma GCC unroll 2
      for (int w = 0; w < W; ++w) c[r][w] = _mm256_fmadd_ps(av, bv[w], c[r][w]);
    }
  }
#pragma GCC unroll 6
  for (int r = 0; r < R; ++r)
#pragma GCC unroll 2
    for (int w = 0; w < W; ++w) {
      if constexpr (Masked)
        _mm256_maskstore_ps(C + r * ldc, mask, c[r][w]);
      else
        _mm256_storeu_ps(C + r * ldc + 8 * w, c[r][w]);
    }
}

// W = 0: the masked panel of the last 1..7 columns.
template <int W, int R>
inline void tile_of(int k, const float* A, long a_row, long a_col, const float* B, long ldb, const float* bias,
                    bool accumulate, float* C, long ldc, __m256i mask) {
  tile<R, W == 0 ? 1 : W, W == 0>(k, A, a_row, a_col, B, ldb, bias, accumulate, C, ldc, mask);
}

// The last m % 6 rows: the tile of exactly R = left rows.
template <int W, int R = 5>
inline void last_rows(int left, int k, const float* A, long a_row, long a_col, const float* B, long ldb,
                      const float* bias, bool accumulate, float* C, long ldc, __m256i mask) {
  if constexpr (R > 0) {
    if (left == R)
      tile_of<W, R>(k, A, a_row, a_col, B, ldb, bias, accumulate, C, ldc, mask);
    else
      last_rows<W, R - 1>(left, k, A, a_row, a_col, B, ldb, bias, accumulate, C, ldc, mask);
  }
}

template <int W>
void panel(int m, int k, const float* A, long a_row, long a_col, const float* B, long ldb, const float* bias,
           bool accumulate, float* C, long ldc, __m256i mask = _mm256_setzero_si256()) {
  int i = 0;
  for (; i + 6 <= m; i += 6)
    tile_of<W, 6>(k, A + i * a_row, a_row, a_col, B, ldb, bias, accumulate, C + i * ldc, ldc, mask);
  last_rows<W>(m - i, k, A + i * a_row, a_row, a_col, B, ldb, bias, accumulate, C + i * ldc, ldc, mask);
}

// exp(x) for 8 floats: 2^n * p(r), r = x - n ln2, |r| <= ln2 / 2, Cephes' degree-6 polynomial
// (relative error about 1e-7). Inputs are clamped to [-87, 87].
inline __m256 exp8(__m256 x) {
  x = _mm256_min_ps(_mm256_max_ps(x, _mm256_set1_ps(-87.f)), _mm256_set1_ps(87.f));
  const __m256 n = _mm256_round_ps(_mm256_mul_ps(x, _mm256_set1_ps(1.44269504088896341f)),
                                   _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m256 r = _mm256_fnmadd_ps(n, _mm256_set1_ps(0.693359375f), x);
  r = _mm256_fnmadd_ps(n, _mm256_set1_ps(-2.12194440e-4f), r);
  __m256 p = _mm256_set1_ps(1.9875691500e-4f);
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.3981999507e-3f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(8.3334519073e-3f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(4.1665795894e-2f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.6666665459e-1f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(5.0000001201e-1f));
  p = _mm256_fmadd_ps(p, _mm256_mul_ps(r, r), _mm256_add_ps(r, _mm256_set1_ps(1.f)));
  const __m256i e = _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(n), _mm256_set1_epi32(127)), 23);
  return _mm256_mul_ps(p, _mm256_castsi256_ps(e));
}

// exp(x) of one float: exp8's lane 0, so a remainder rounds as the vectors do.
inline float exp1(float x) { return _mm256_cvtss_f32(exp8(_mm256_set1_ps(x))); }

// e = exp(-2u), u gelu.h's sqrt(2 / pi) (x + 0.044715 x^3) with one FMA.
inline __m256 gelu_exp(__m256 v) {
  const __m256 v3 = _mm256_mul_ps(_mm256_mul_ps(v, v), v);
  const __m256 u = _mm256_mul_ps(_mm256_set1_ps(static_cast<float>(kGeluScale)),
                                 _mm256_fmadd_ps(_mm256_set1_ps(static_cast<float>(kGeluCubic)), v3, v));
  return exp8(_mm256_mul_ps(_mm256_set1_ps(-2.f), u));
}

// The sum of 8 lanes, in a fixed order.
inline float sum8(__m256 v) {
  const __m128 h = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  const __m128 q = _mm_add_ps(h, _mm_movehl_ps(h, h));
  return _mm_cvtss_f32(_mm_add_ss(q, _mm_movehdup_ps(q)));
}

inline float max8(__m256 v) {
  const __m128 h = _mm_max_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  const __m128 q = _mm_max_ps(h, _mm_movehl_ps(h, h));
  return _mm_cvtss_f32(_mm_max_ss(q, _mm_movehdup_ps(q)));
}

}  // namespace

// layer_norm.h's formula, 8 lanes at a time: mean, then the biased variance around it.
float layer_norm_row(const float* x, const float* g, const float* b, int d, float* y, float* xhat) {
  __m256 acc = _mm256_setzero_ps();
  for (int i = 0; i < d; i += 8) acc = _mm256_add_ps(acc, _mm256_loadu_ps(x + i));
  const __m256 mean = _mm256_set1_ps(sum8(acc) / static_cast<float>(d));
  acc = _mm256_setzero_ps();
  for (int i = 0; i < d; i += 8) {
    const __m256 c = _mm256_sub_ps(_mm256_loadu_ps(x + i), mean);
    acc = _mm256_fmadd_ps(c, c, acc);
  }
  const float rstd = 1.f / __builtin_sqrtf(sum8(acc) / static_cast<float>(d) + static_cast<float>(kLayerNormEps));
  const __m256 r = _mm256_set1_ps(rstd);
  for (int i = 0; i < d; i += 8) {
    const __m256 h = _mm256_mul_ps(_mm256_sub_ps(_mm256_loadu_ps(x + i), mean), r);
    if (xhat) _mm256_storeu_ps(xhat + i, h);
    _mm256_storeu_ps(y + i, _mm256_fmadd_ps(h, _mm256_loadu_ps(g + i), _mm256_loadu_ps(b + i)));
  }
  return rstd;
}

// softmax.h's formula: exp(s_j - max s) / sum; the remainder of 8 through exp1.
void softmax(float* s, int n) {
  int j = 0;
  float mx = -__builtin_inff();
  if (n >= 8) {
    __m256 m = _mm256_loadu_ps(s);
    for (j = 8; j + 8 <= n; j += 8) m = _mm256_max_ps(m, _mm256_loadu_ps(s + j));
    mx = max8(m);
  }
  for (; j < n; ++j) mx = s[j] > mx ? s[j] : mx;
  const __m256 vmx = _mm256_set1_ps(mx);
  __m256 acc = _mm256_setzero_ps();
  for (j = 0; j + 8 <= n; j += 8) {
    const __m256 e = exp8(_mm256_sub_ps(_mm256_loadu_ps(s + j), vmx));
    _mm256_storeu_ps(s + j, e);
    acc = _mm256_add_ps(acc, e);
  }
  float sum = sum8(acc);
  for (; j < n; ++j) sum += (s[j] = exp1(s[j] - mx));
  const __m256 inv = _mm256_set1_ps(1.f / sum);
  for (j = 0; j + 8 <= n; j += 8) _mm256_storeu_ps(s + j, _mm256_mul_ps(_mm256_loadu_ps(s + j), inv));
  for (; j < n; ++j) s[j] *= 1.f / sum;
}

void gemm(int m, int n, int k, const float* A, long a_row, long a_col, const float* B, long ldb, const float* bias,
          bool accumulate, float* C, long ldc) {
  int j = 0;
  for (; j + 16 <= n; j += 16)
    panel<2>(m, k, A, a_row, a_col, B + j, ldb, bias ? bias + j : nullptr, accumulate, C + j, ldc);
  if (j + 8 <= n) {
    panel<1>(m, k, A, a_row, a_col, B + j, ldb, bias ? bias + j : nullptr, accumulate, C + j, ldc);
    j += 8;
  }
  if (j < n)  // the last 1..7 columns
    panel<0>(m, k, A, a_row, a_col, B + j, ldb, bias ? bias + j : nullptr, accumulate, C + j, ldc, tail_mask(n - j));
}

// gelu(x) = 0.5 x (1 + tanh(u)) = x / (1 + exp(-2u)); the last 1..7 values under a lane mask.
void gelu(float* x, int count) {
  const auto gelu8 = [](__m256 v) { return _mm256_div_ps(v, _mm256_add_ps(_mm256_set1_ps(1.f), gelu_exp(v))); };
  int i = 0;
  for (; i + 8 <= count; i += 8) _mm256_storeu_ps(x + i, gelu8(_mm256_loadu_ps(x + i)));
  if (i < count) {
    const __m256i m = tail_mask(count - i);
    _mm256_maskstore_ps(x + i, m, gelu8(_mm256_maskload_ps(x + i, m)));
  }
}

// th = tanh(u) = (1 - e) / (1 + e), e = exp(-2u); act = 0.5 z (1 + th); the last 1..7 values under
// a lane mask.
void gelu_with_tanh(const float* z, float* th, float* act, long count) {
  const __m256 one = _mm256_set1_ps(1.f), half = _mm256_set1_ps(0.5f);
  const auto eight = [&](long i, __m256i m, bool masked) {
    const __m256 v = masked ? _mm256_maskload_ps(z + i, m) : _mm256_loadu_ps(z + i);
    const __m256 e = gelu_exp(v);
    const __m256 t = _mm256_div_ps(_mm256_sub_ps(one, e), _mm256_add_ps(one, e));
    const __m256 a = _mm256_mul_ps(_mm256_mul_ps(half, v), _mm256_add_ps(one, t));
    if (masked) {
      _mm256_maskstore_ps(th + i, m, t);
      _mm256_maskstore_ps(act + i, m, a);
    } else {
      _mm256_storeu_ps(th + i, t);
      _mm256_storeu_ps(act + i, a);
    }
  };
  long i = 0;
  for (; i + 8 <= count; i += 8) eight(i, tail_mask(8), false);
  if (i < count) eight(i, tail_mask(count - i), true);
}

}  // namespace set::kernels::avx2
