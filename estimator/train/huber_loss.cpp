#include "estimator/train/huber_loss.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace set {

std::string training_loss_name(double delta) {
  if (delta <= 0) return "normalized MSE";
  char text[64];
  std::snprintf(text, sizeof text, "normalized Huber loss (δ %g)", delta);
  return text;
}

double huber_surrogate(const float* pred, const float* target, size_t n, double delta, float* surrogate) {
  double loss = 0;
  for (size_t i = 0; i < n; ++i) {
    const double r = static_cast<double>(pred[i]) - target[i];
    const double a = std::abs(r);
    loss += a <= delta ? r * r : 2 * delta * a - delta * delta;
    surrogate[i] = static_cast<float>(pred[i] - std::clamp(r, -delta, delta));
  }
  return loss;
}

const float* HuberTargets::fit(const float* pred, const float* target, size_t n, double& loss) {
  if (delta_ <= 0) return target;
  surrogate_.resize(n);
  loss = huber_surrogate(pred, target, n, delta_, surrogate_.data());
  return surrogate_.data();
}

}  // namespace set
