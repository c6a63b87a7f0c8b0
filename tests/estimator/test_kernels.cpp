// kernels.h: the matrix product against a double-precision reference for every shape the tiles
// and their remainders meet, either layout of A, with bias or accumulating; a tile's result does
// not depend on where the product starts (the inference computes single rows of what training
// computes whole); nothing outside C is written; LayerNorm, softmax and GELU against their plain
// formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/random.h"
#include "estimator/nn/gelu.h"
#include "estimator/nn/kernels.h"
#include "estimator/nn/layer_norm.h"
#include "estimator/nn/softmax.h"

using namespace set;

namespace {

std::vector<float> random_values(size_t n, uint64_t seed) {
  Rng rng(seed);
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng.normal());
  return v;
}

struct Product {
  int m, n, k;
  bool a_transposed;  // A stored as (k, m) row-major: a_row = 1, a_col = m
  bool bias, accumulate;
};

// C (m, n), its rows ldc = n + 3 apart: the 3 columns past n must keep their sentinel.
constexpr float kSentinel = 12345.f;

std::vector<float> run(const Product& p, const std::vector<float>& A, const std::vector<float>& B,
                       const std::vector<float>& bias, bool portable) {
  const long ldc = p.n + 3;
  std::vector<float> C(static_cast<size_t>(p.m) * ldc, kSentinel);
  if (p.accumulate)
    for (int i = 0; i < p.m; ++i)
      for (int j = 0; j < p.n; ++j) C[i * ldc + j] = 0.25f * static_cast<float>(i - j);
  const long a_row = p.a_transposed ? 1 : p.k, a_col = p.a_transposed ? p.m : 1;
  auto* f = portable ? &kernels::gemm_portable
                     : static_cast<void (*)(int, int, int, const float*, long, long, const float*, long, const float*,
                                            bool, float*, long)>(&kernels::gemm);
  f(p.m, p.n, p.k, A.data(), a_row, a_col, B.data(), p.n, p.bias ? bias.data() : nullptr, p.accumulate, C.data(), ldc);
  return C;
}

}  // namespace

TEST(Gemm, MatchesADoublePrecisionProductForEveryTileRemainderLayoutAndMode) {
  int cases = 0;
  for (int m : {1, 2, 5, 6, 7, 13, 39})
    for (int n : {1, 4, 7, 8, 9, 15, 16, 17, 39, 47, 64})
      for (int k : {1, 5, 16, 64})
        for (int mode = 0; mode < 8; ++mode) {
          const Product p{m, n, k, (mode & 1) != 0, (mode & 2) != 0, (mode & 4) != 0};
          const auto A = random_values(static_cast<size_t>(m) * k, 1 + cases);
          const auto B = random_values(static_cast<size_t>(k) * n, 2 + cases);
          const auto bias = random_values(n, 3 + cases);
          const std::vector<float> C = run(p, A, B, bias, false), P = run(p, A, B, bias, true);
          const long ldc = n + 3;
          for (int i = 0; i < m; ++i) {
            for (int j = 0; j < n; ++j) {
              double want = p.accumulate ? 0.25 * (i - j) : p.bias ? bias[j] : 0.0, size = std::abs(want);
              for (int q = 0; q < k; ++q) {
                const double a = p.a_transposed ? A[static_cast<size_t>(q) * m + i] : A[static_cast<size_t>(i) * k + q];
                want += a * B[static_cast<size_t>(q) * n + j];
                size += std::abs(a * B[static_cast<size_t>(q) * n + j]);
              }
              ASSERT_NEAR(C[i * ldc + j], want, 1e-6 * size + 1e-7) << m << "x" << n << "x" << k << " mode " << mode;
              ASSERT_NEAR(P[i * ldc + j], want, 1e-6 * size + 1e-7) << m << "x" << n << "x" << k << " mode " << mode;
            }
            for (int j = n; j < ldc; ++j) ASSERT_EQ(C[i * ldc + j], kSentinel) << "wrote past column " << n;
          }
          ++cases;
        }
  EXPECT_EQ(cases, 7 * 11 * 4 * 8);
}

// The same element, whatever tile or remainder computes it: a product started at row r0 and
// column c0 gives bit for bit the whole product's values there.
TEST(Gemm, AnElementIsTheSameBitsWhereverTheProductStarts) {
  const int m = 39, n = 47, k = 64;
  const auto A = random_values(static_cast<size_t>(m) * k, 7), B = random_values(static_cast<size_t>(k) * n, 8);
  const auto bias = random_values(n, 9);
  std::vector<float> whole(static_cast<size_t>(m) * n);
  kernels::gemm(m, n, k, A.data(), k, 1, B.data(), n, bias.data(), false, whole.data(), n);
  for (int r0 : {1, 5, 38})
    for (int c0 : {3, 9, 40}) {
      std::vector<float> part(static_cast<size_t>(m - r0) * (n - c0));
      kernels::gemm(m - r0, n - c0, k, A.data() + r0 * k, k, 1, B.data() + c0, n, bias.data() + c0, false, part.data(),
                    n - c0);
      for (int i = r0; i < m; ++i)
        for (int j = c0; j < n; ++j)
          ASSERT_EQ(part[static_cast<size_t>(i - r0) * (n - c0) + (j - c0)], whole[static_cast<size_t>(i) * n + j])
              << "row " << i << " column " << j << " from (" << r0 << ", " << c0 << ")";
    }
}

TEST(Kernels, LayerNormSoftmaxAndGeluMatchTheirPlainFormulas) {
  for (int d : {8, 16, 64, 128, 12}) {  // 12: no AVX2 version, the plain loop
    const auto x = random_values(d, 10 + d), g = random_values(d, 11 + d), b = random_values(d, 12 + d);
    std::vector<float> y(d), xhat(d), y_plain(d), xhat_plain(d);
    const float rstd = layer_norm_row(x.data(), g.data(), b.data(), d, y.data(), xhat.data());
    const float rstd_plain =
        layer_norm_row_portable(x.data(), g.data(), b.data(), d, y_plain.data(), xhat_plain.data());
    EXPECT_NEAR(rstd, rstd_plain, 1e-6 * rstd_plain) << d;
    for (int i = 0; i < d; ++i) {
      EXPECT_NEAR(y[i], y_plain[i], 1e-5) << d;
      EXPECT_NEAR(xhat[i], xhat_plain[i], 1e-5) << d;
    }
  }
  for (int n : {1, 3, 8, 9, 16, 39, 40}) {
    auto s = random_values(n, 20 + n), plain = s;
    for (float& v : s) v *= 4.f;
    for (float& v : plain) v *= 4.f;
    softmax(s.data(), n);
    softmax_portable(plain.data(), n);
    double sum = 0;
    for (int j = 0; j < n; ++j) {
      EXPECT_NEAR(s[j], plain[j], 1e-6) << n;
      sum += s[j];
    }
    EXPECT_NEAR(sum, 1.0, 1e-6) << n;
  }
  const int count = 8 * 40 + 5;
  auto z = random_values(count, 30);
  for (float& v : z) v *= 3.f;
  z[0] = 12.f, z[1] = -12.f, z[2] = 1e-4f, z[3] = 0.f;
  std::vector<float> th(count), act(count), inplace = z;
  kernels::gelu_with_tanh(z.data(), th.data(), act.data(), count);
  kernels::gelu(inplace.data(), count);
  for (int i = 0; i < count; ++i) {
    const double u = kGeluScale * (z[i] + kGeluCubic * std::pow(double(z[i]), 3));
    EXPECT_NEAR(th[i], std::tanh(u), 2e-7) << z[i];
    EXPECT_NEAR(act[i], 0.5 * z[i] * (1 + std::tanh(u)), 2e-6 * (1 + std::abs(z[i]))) << z[i];
    EXPECT_NEAR(inplace[i], act[i], 2e-6 * (1 + std::abs(z[i]))) << z[i];
  }
}
