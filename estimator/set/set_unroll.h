#pragma once
// SET's unrolled (pushforward) training pass: pass 0 reads the o' tokens of the batch (teacher-forced,
// noisy when asked); pass k = 1..K reads, as the o' token of each step, pass k-1's prediction for
// that step, the value the estimator feeds back at run time. The loss is the last pass's sum of
// squared errors. After K passes the first K + 1 steps of each window see exactly the feedback they
// would see running on their own; later steps see a K-times refined guess of it.
//
// The backward pass either treats the fed-back predictions as data (gradient off: only pass K is
// differentiated, the pushforward trick) or carries the gradient at each pass's fed-in o' tokens
// back into the previous pass's predictions (gradient on: the exact gradient of the unrolled loss).
#include <cstdint>
#include <vector>

#include "estimator/set/set_forward.h"

namespace set {

template <typename T>
struct SetUnrollCache {
  std::vector<SetCache<T>> passes;   // K + 1
  std::vector<std::vector<T>> fed;   // K: pass k + 1's o' tokens (B, n, priv_dim), pass k's predictions
};

// The dropout seed of pass k of K: the last pass uses dropout_seed itself, so K = 0 is set_forward.
uint64_t unroll_pass_seed(uint64_t dropout_seed, int pass, int passes);

// Runs passes 0..steps; returns the last pass's sum of squared errors (0 without targets).
template <typename T>
T set_unrolled_forward(const SetConfig& config, const SetLayout& layout, const T* params, const SetBatch<T>& batch,
                       int steps, double dropout_p, uint64_t dropout_seed, SetUnrollCache<T>& cache);

// Accumulates into grad the gradient of loss_scale * (the last pass's sum of squared errors).
template <typename T>
void set_unrolled_backward(const SetConfig& config, const SetLayout& layout, const T* params, const SetBatch<T>& batch,
                           const SetUnrollCache<T>& cache, bool through_feedback, T loss_scale, T* grad);

}  // namespace set
