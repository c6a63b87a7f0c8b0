#pragma once
// Wilson score interval for a binomial proportion (95 % by default).
#include <array>
#include <cmath>

namespace set {

inline std::array<double, 2> wilson_interval(int successes, int trials, double z = 1.959964) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = trials, p = successes / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace set
