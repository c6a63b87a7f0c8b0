#pragma once
// Small dense kernels of SET and the MLP, over caller-owned buffers: the matrix product of every
// training and inference pass, LayerNorm, softmax and GELU. Each picks its AVX2 + FMA version
// (kernels_avx2.cpp) at run time where the CPU has it, a portable loop elsewhere; both sum in the
// same order for a given CPU, so results do not depend on the thread count.
#include <type_traits>
#include <vector>

namespace set::kernels {

// C (m, n) = A (m, k) B (k, n) + bias, or C += A B when accumulate (bias unused then).
// A's element (i, p) is at A[i * a_row + p * a_col]: a_col = 1 reads a row-major matrix, a_row = 1
// the transpose of one. B and C are row-major with row strides ldb and ldc; bias is (n) or null.
// Each C element sums its k products in order p = 0..k-1 after its initial value (fused
// multiply-adds with AVX2), so the tiling never changes a result. double (the gradient check)
// always runs the portable loop. T is float or double (bias may be a plain nullptr).
template <typename T>
void gemm(int m, int n, int k, const T* A, long a_row, long a_col, const T* B, long ldb,
          const std::type_identity_t<T>* bias, bool accumulate, T* C, long ldc);

// The portable loop behind gemm, which the tests hold the AVX2 kernel to.
void gemm_portable(int m, int n, int k, const float* A, long a_row, long a_col, const float* B, long ldb,
                   const float* bias, bool accumulate, float* C, long ldc);

// layer_norm.h's layer_norm_row and softmax.h's softmax for float (AVX2 where d, n allow).
float layer_norm_row(const float* x, const float* g, const float* b, int d, float* y, float* xhat);
void softmax(float* s, int n);

// At (cols, rows), row-major <- A (rows, cols) with row stride lda, transposed: a Linear weight
// for gemm's B, or one head's keys or values out of the (tokens, 3d) qkv rows.
template <typename T>
void transpose(const T* A, int rows, int cols, long lda, T* At) {
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) At[static_cast<long>(c) * rows + r] = A[r * lda + c];
}

// Appends W (out, in), a Linear weight as trained, transposed to (in, out) for matmul_bias, and
// returns where it starts in wt. wt must be reserved for every append (pointers stay valid).
const float* append_transposed(std::vector<float>& wt, const float* W, int out, int in);

// Y = X Wt + b for rows 0..n-1, where X is (n, in) with row stride ldx, Wt is (in, out) with row
// stride ldw (a Linear weight stored transposed), b is (out) or null, Y is (n, out) with stride ldy.
void matmul_bias(const float* X, int n, int in, int ldx, const float* Wt, int ldw, const float* b, int out, float* Y,
                 int ldy);

// GELU in place (gelu.h's formula; AVX2: with FMA and exp). LayerNorm, softmax and the token
// layout of a tick are the training pass's own: layer_norm.h, softmax.h, tokens.h.
void gelu(float* x, int count);
// act = gelu(z) and th = tanh(u) (gelu.h's u), for the training pass's backward step; count values.
void gelu_with_tanh(const float* z, float* th, float* act, long count);

bool using_avx2();  // the kernels run their AVX2 versions (the CPU has AVX2 and FMA, and they are enabled)
// false: every kernel runs its portable loop, as on a CPU without AVX2 and FMA (the golden tests
// hold both to the same values); true: the AVX2 versions again where the CPU has them. Call it
// while no kernel runs.
void set_avx2_enabled(bool enabled);

}  // namespace set::kernels
