#pragma once
// The constants of SET's ops, in a header of their own with no includes, so that every version of
// an op reads the same ones: layer_norm.h and gelu.h, and kernels_avx2.cpp (which may include no
// library header: kernels_avx2.h says why).
namespace set {

constexpr double kLayerNormEps = 1e-5;             // PyTorch's nn.LayerNorm default
constexpr double kGeluScale = 0.7978845608028654;  // sqrt(2 / pi), GELU's tanh form
constexpr double kGeluCubic = 0.044715;

}  // namespace set
