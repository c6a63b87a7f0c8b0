#include "estimator/nn/kernels.h"

#include <atomic>

#include "estimator/nn/gelu.h"
#include "estimator/nn/kernels_avx2.h"
#include "estimator/nn/layer_norm.h"
#include "estimator/nn/softmax.h"

namespace set::kernels {

namespace {

template <typename T>
void gemm_loop(int m, int n, int k, const T* A, long a_row, long a_col, const T* B, long ldb, const T* bias,
               bool accumulate, T* C, long ldc) {
  for (int i = 0; i < m; ++i) {
    T* c = C + i * ldc;
    if (!accumulate)
      for (int j = 0; j < n; ++j) c[j] = bias ? bias[j] : T(0);
    for (int p = 0; p < k; ++p) {
      const T a = A[i * a_row + p * a_col];
      const T* b = B + p * ldb;
      for (int j = 0; j < n; ++j) c[j] += a * b[j];
    }
  }
}

const bool kCpuHasAvx2 = [] {
  __builtin_cpu_init();  // needed before __builtin_cpu_supports during static initialization
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}();
std::atomic<bool> avx2_enabled{kCpuHasAvx2};  // false: the portable loops (set_avx2_enabled)

bool avx2_on() { return avx2_enabled.load(std::memory_order_relaxed); }

}  // namespace

bool using_avx2() { return avx2_on(); }
void set_avx2_enabled(bool enabled) { avx2_enabled = enabled && kCpuHasAvx2; }

template <typename T>
void gemm(int m, int n, int k, const T* A, long a_row, long a_col, const T* B, long ldb,
          const std::type_identity_t<T>* bias, bool accumulate, T* C, long ldc) {
  if constexpr (std::is_same_v<T, float>)
    if (avx2_on()) return avx2::gemm(m, n, k, A, a_row, a_col, B, ldb, bias, accumulate, C, ldc);
  gemm_loop(m, n, k, A, a_row, a_col, B, ldb, bias, accumulate, C, ldc);
}
template void gemm<float>(int, int, int, const float*, long, long, const float*, long, const float*, bool, float*,
                          long);
template void gemm<double>(int, int, int, const double*, long, long, const double*, long, const double*, bool, double*,
                           long);

void gemm_portable(int m, int n, int k, const float* A, long a_row, long a_col, const float* B, long ldb,
                   const float* bias, bool accumulate, float* C, long ldc) {
  gemm_loop(m, n, k, A, a_row, a_col, B, ldb, bias, accumulate, C, ldc);
}

float layer_norm_row(const float* x, const float* g, const float* b, int d, float* y, float* xhat) {
  if (avx2_on() && d % 8 == 0) return avx2::layer_norm_row(x, g, b, d, y, xhat);
  return layer_norm_row_portable(x, g, b, d, y, xhat);
}

void softmax(float* s, int n) {
  if (avx2_on())
    avx2::softmax(s, n);
  else
    softmax_portable(s, n);
}

const float* append_transposed(std::vector<float>& wt, const float* W, int out, int in) {
  const size_t at = wt.size();
  wt.resize(at + static_cast<size_t>(in) * out);
  transpose(W, out, in, in, wt.data() + at);
  return wt.data() + at;
}

void matmul_bias(const float* X, int n, int in, int ldx, const float* Wt, int ldw, const float* b, int out, float* Y,
                 int ldy) {
  gemm(n, out, in, X, ldx, 1, Wt, ldw, b, false, Y, ldy);
}

void gelu(float* x, int count) {
  if (avx2_on()) {
    avx2::gelu(x, count);
    return;
  }
  for (int i = 0; i < count; ++i) x[i] = set::gelu(x[i]);
}

void gelu_with_tanh(const float* z, float* th, float* act, long count) {
  if (avx2_on()) {
    avx2::gelu_with_tanh(z, th, act, count);
    return;
  }
  for (long i = 0; i < count; ++i) {
    th[i] = std::tanh(gelu_tanh_arg<float>(z[i]));
    act[i] = gelu_from_tanh<float>(z[i], th[i]);
  }
}

}  // namespace set::kernels
