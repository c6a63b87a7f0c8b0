#pragma once
// Small dense kernels for the per-tick inference path: plain loops over caller-owned buffers,
// no allocation. The matrix product picks an AVX2+FMA version at run time where the CPU has it.
#include <vector>

namespace set::kernels {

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

bool using_avx2();

}  // namespace set::kernels
