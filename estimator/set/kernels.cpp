#include "estimator/set/kernels.h"

#include <immintrin.h>

#include "estimator/set/gelu.h"

namespace set::kernels {

namespace {

void matmul_portable(const float* X, int n, int in, int ldx, const float* Wt, int ldw, const float* b, int out,
                     float* Y, int ldy) {
  for (int i = 0; i < n; ++i) {
    float* y = Y + static_cast<long>(i) * ldy;
    for (int j = 0; j < out; ++j) y[j] = b ? b[j] : 0.f;
    const float* x = X + static_cast<long>(i) * ldx;
    for (int k = 0; k < in; ++k) {
      const float a = x[k];
      const float* w = Wt + static_cast<long>(k) * ldw;
      for (int j = 0; j < out; ++j) y[j] += a * w[j];
    }
  }
}

// 4 rows x 16 columns of accumulators in registers; remainders go to the portable loop.
__attribute__((target("avx2,fma"))) void matmul_avx2(const float* X, int n, int in, int ldx, const float* Wt,
                                                       int ldw, const float* b, int out, float* Y, int ldy) {
  const int out16 = out / 16 * 16;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    for (int j = 0; j < out16; j += 16) {
      __m256 acc[4][2];
      const __m256 b0 = b ? _mm256_loadu_ps(b + j) : _mm256_setzero_ps();
      const __m256 b1 = b ? _mm256_loadu_ps(b + j + 8) : _mm256_setzero_ps();
      for (int r = 0; r < 4; ++r) acc[r][0] = b0, acc[r][1] = b1;
      const float* x = X + static_cast<long>(i) * ldx;
      for (int k = 0; k < in; ++k) {
        const float* w = Wt + static_cast<long>(k) * ldw + j;
        const __m256 w0 = _mm256_loadu_ps(w), w1 = _mm256_loadu_ps(w + 8);
        for (int r = 0; r < 4; ++r) {
          const __m256 a = _mm256_broadcast_ss(x + static_cast<long>(r) * ldx + k);
          acc[r][0] = _mm256_fmadd_ps(a, w0, acc[r][0]);
          acc[r][1] = _mm256_fmadd_ps(a, w1, acc[r][1]);
        }
      }
      for (int r = 0; r < 4; ++r) {
        float* y = Y + static_cast<long>(i + r) * ldy + j;
        _mm256_storeu_ps(y, acc[r][0]);
        _mm256_storeu_ps(y + 8, acc[r][1]);
      }
    }
  }
  for (; i < n; ++i) {
    const float* x = X + static_cast<long>(i) * ldx;
    for (int j = 0; j < out16; j += 16) {
      __m256 a0 = b ? _mm256_loadu_ps(b + j) : _mm256_setzero_ps();
      __m256 a1 = b ? _mm256_loadu_ps(b + j + 8) : _mm256_setzero_ps();
      for (int k = 0; k < in; ++k) {
        const float* w = Wt + static_cast<long>(k) * ldw + j;
        const __m256 a = _mm256_broadcast_ss(x + k);
        a0 = _mm256_fmadd_ps(a, _mm256_loadu_ps(w), a0);
        a1 = _mm256_fmadd_ps(a, _mm256_loadu_ps(w + 8), a1);
      }
      float* y = Y + static_cast<long>(i) * ldy + j;
      _mm256_storeu_ps(y, a0);
      _mm256_storeu_ps(y + 8, a1);
    }
  }
  if (out16 < out)
    matmul_portable(X, n, in, ldx, Wt + out16, ldw, b ? b + out16 : nullptr, out - out16, Y + out16, ldy);
}

// exp(x) for 8 floats: 2^n * p(r), r = x - n ln2, |r| <= ln2 / 2, Cephes' degree-6 polynomial
// (relative error about 1e-7). Inputs are clamped to [-87, 87].
__attribute__((target("avx2,fma"))) __m256 exp_avx2(__m256 x) {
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

void gelu_portable(float* x, int count) {
  for (int i = 0; i < count; ++i) x[i] = set::gelu(x[i]);
}

// gelu(x) = 0.5 x (1 + tanh(u)) = x / (1 + exp(-2u)), u = kGeluScale (x + kGeluCubic x^3) as in
// gelu.h (here with one FMA); the remainder of 8 goes to the portable loop.
__attribute__((target("avx2,fma"))) void gelu_avx2(float* x, int count) {
  int i = 0;
  for (; i + 8 <= count; i += 8) {
    const __m256 v = _mm256_loadu_ps(x + i);
    const __m256 v3 = _mm256_mul_ps(_mm256_mul_ps(v, v), v);
    const __m256 u = _mm256_mul_ps(_mm256_set1_ps(static_cast<float>(kGeluScale)), _mm256_fmadd_ps(_mm256_set1_ps(static_cast<float>(kGeluCubic)), v3, v));
    const __m256 e = exp_avx2(_mm256_mul_ps(_mm256_set1_ps(-2.f), u));
    _mm256_storeu_ps(x + i, _mm256_div_ps(v, _mm256_add_ps(_mm256_set1_ps(1.f), e)));
  }
  gelu_portable(x + i, count - i);
}

const bool kHasAvx2 = [] {
  __builtin_cpu_init();  // needed before __builtin_cpu_supports during static initialization
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}();

}  // namespace

bool using_avx2() { return kHasAvx2; }

const float* append_transposed(std::vector<float>& wt, const float* W, int out, int in) {
  const size_t at = wt.size();
  wt.resize(at + static_cast<size_t>(in) * out);
  for (int o = 0; o < out; ++o)
    for (int i = 0; i < in; ++i) wt[at + static_cast<size_t>(i) * out + o] = W[static_cast<size_t>(o) * in + i];
  return wt.data() + at;
}

void matmul_bias(const float* X, int n, int in, int ldx, const float* Wt, int ldw, const float* b, int out, float* Y,
                 int ldy) {
  if (kHasAvx2) matmul_avx2(X, n, in, ldx, Wt, ldw, b, out, Y, ldy);
  else matmul_portable(X, n, in, ldx, Wt, ldw, b, out, Y, ldy);
}

void gelu(float* x, int count) {
  if (kHasAvx2) gelu_avx2(x, count);
  else gelu_portable(x, count);
}

}  // namespace set::kernels
