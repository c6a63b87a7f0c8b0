#include "estimator/nn/adamw.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace set {

AdamW::AdamW(const ParamList& params, const AdamWConfig& config)
    : config_(config), m_(params.total(), 0.f), v_(params.total(), 0.f), decay_(params.total(), 0) {
  for (const auto& t : params.tensors())
    for (size_t i = 0; i < t.count; ++i) decay_[t.offset + i] = t.decay ? 1 : 0;
}

void AdamW::step(float* p, const float* g, double lr) {
  ++t_;
  const double b1 = config_.beta1, b2 = config_.beta2;
  const double c1 = 1.0 - std::pow(b1, t_), c2 = 1.0 - std::pow(b2, t_);
  const float step_size = static_cast<float>(lr / c1);
  const float inv_sqrt_c2 = static_cast<float>(1.0 / std::sqrt(c2));
  const float decay = static_cast<float>(1.0 - lr * config_.weight_decay);
  const float fb1 = static_cast<float>(b1), fb2 = static_cast<float>(b2), eps = static_cast<float>(config_.eps);
  for (size_t i = 0; i < m_.size(); ++i) {
    m_[i] = fb1 * m_[i] + (1.f - fb1) * g[i];
    v_[i] = fb2 * v_[i] + (1.f - fb2) * g[i] * g[i];
    if (decay_[i]) p[i] *= decay;
    p[i] -= step_size * m_[i] / (std::sqrt(v_[i]) * inv_sqrt_c2 + eps);
  }
}

void AdamW::restore(const std::vector<float>& m, const std::vector<float>& v, int steps_taken) {
  if (m.size() != m_.size() || v.size() != v_.size())
    throw std::invalid_argument("AdamW::restore: " + std::to_string(m.size()) + " and " + std::to_string(v.size()) +
                                " moments for " + std::to_string(m_.size()) + " parameters");
  m_ = m;
  v_ = v;
  t_ = steps_taken;
}

double warmup_cosine_lr(int step, int warmup_steps, int total_steps, double peak_lr, double min_lr) {
  if (warmup_steps > 0 && step < warmup_steps) return peak_lr * (step + 1) / warmup_steps;
  if (total_steps <= warmup_steps) return peak_lr;
  double progress = static_cast<double>(step - warmup_steps) / (total_steps - warmup_steps);
  if (progress > 1) progress = 1;
  return min_lr + 0.5 * (peak_lr - min_lr) * (1.0 + std::cos(3.14159265358979323846 * progress));
}

double clip_global_norm(float* grad, size_t count, double max_norm) {
  double sum = 0;
  for (size_t i = 0; i < count; ++i) sum += static_cast<double>(grad[i]) * grad[i];
  const double norm = std::sqrt(sum);
  if (max_norm > 0 && norm > max_norm) {
    const float s = static_cast<float>(max_norm / (norm + 1e-12));
    for (size_t i = 0; i < count; ++i) grad[i] *= s;
  }
  return norm;
}

}  // namespace set
