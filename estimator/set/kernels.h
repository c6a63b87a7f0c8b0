#pragma once
// Small dense kernels for the per-tick inference path: plain loops over caller-owned buffers,
// no allocation. The matrix product picks an AVX2+FMA version at run time where the CPU has it.
namespace set::kernels {

// Y = X Wt + b for rows 0..n-1, where X is (n, in) with row stride ldx, Wt is (in, out) with row
// stride ldw (a Linear weight stored transposed), b is (out) or null, Y is (n, out) with stride ldy.
void matmul_bias(const float* X, int n, int in, int ldx, const float* Wt, int ldw, const float* b, int out, float* Y,
                 int ldy);

// y = LayerNorm(x) * g + b over d values (y may alias x).
void layer_norm(const float* x, const float* g, const float* b, int d, float* y);

// In place, tanh approximation (as in training).
void gelu(float* x, int count);

bool using_avx2();

}  // namespace set::kernels
