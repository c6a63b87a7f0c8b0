#include "estimator/train/huber_loss.h"

#include <algorithm>
#include <cmath>

namespace set {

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
