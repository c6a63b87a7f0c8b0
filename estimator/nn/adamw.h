#pragma once
// AdamW (Loshchilov & Hutter): Adam with decoupled weight decay, applied only to the tensors the
// model marks for decay (Linear weights; never LayerNorm gains, biases or embeddings). The step
// is PyTorch's torch.optim.AdamW: p *= 1 - lr wd; p -= lr m_hat / (sqrt(v_hat) + eps).
// Also here: the learning-rate schedule and global-norm gradient clipping.
#include <cstddef>
#include <vector>

#include "estimator/nn/params.h"

namespace set {

struct AdamWConfig {
  double beta1 = 0.9;
  double beta2 = 0.95;
  double eps = 1e-8;
  double weight_decay = 0.1;
};

class AdamW {
 public:
  AdamW(const ParamList& params, const AdamWConfig& config);
  void step(float* params, const float* grad, double learning_rate);
  int steps_taken() const { return t_; }
  // The moments and the step count, for checkpoints that resume bit-identically.
  const std::vector<float>& first_moment() const { return m_; }
  const std::vector<float>& second_moment() const { return v_; }
  // Throws std::invalid_argument when the sizes do not match the parameter count.
  void restore(const std::vector<float>& first_moment, const std::vector<float>& second_moment, int steps_taken);

 private:
  AdamWConfig config_;
  std::vector<float> m_, v_;
  std::vector<unsigned char> decay_;  // per parameter
  int t_ = 0;
};

// Linear warm-up from 0 to peak over warmup_steps, then cosine decay to min_lr at total_steps.
double warmup_cosine_lr(int step, int warmup_steps, int total_steps, double peak_lr, double min_lr);

// Scales grad so its global L2 norm is at most max_norm (no-op if max_norm <= 0). Returns the norm
// before clipping.
double clip_global_norm(float* grad, size_t count, double max_norm);

}  // namespace set
