#pragma once
// The AVX2 + FMA versions of kernels.h's functions, in kernels_avx2.cpp: the only file built with
// -mavx2 -mfma. kernels.cpp calls them when the CPU has both (checked once at start-up), so the
// binary still runs on any x86-64. The file includes no library header (only the intrinsics and
// op_constants.h, which includes nothing): a template or inline function of another library built
// with AVX2 there could be picked by the linker for the whole program (one definition rule).
namespace set::kernels::avx2 {

void gemm(int m, int n, int k, const float* A, long a_row, long a_col, const float* B, long ldb, const float* bias,
          bool accumulate, float* C, long ldc);
void gelu(float* x, int count);
// d a multiple of 8.
float layer_norm_row(const float* x, const float* g, const float* b, int d, float* y, float* xhat);
void softmax(float* s, int n);
void gelu_with_tanh(const float* z, float* th, float* act, long count);

}  // namespace set::kernels::avx2
