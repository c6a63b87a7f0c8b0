#pragma once
// The cross-entropy method: sample a Gaussian population, keep the elites, refit, repeat.
// Deterministic for a seed whatever the thread count (candidates are drawn before evaluation,
// and scored by index).
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace set {

struct CemOptions {
  int population = 24, elites = 6, iterations = 12, threads = 2;
  uint64_t seed = 1;
  double min_std_fraction = 0.02;  // of each bound's width: keeps searching
};

struct CemIteration {
  int iteration = 0;
  double best = 0, elite_mean = 0, best_so_far = 0;
};

struct CemResult {
  std::vector<double> best;
  double best_score = -1e300;
  std::vector<CemIteration> history;
};

using CemObjective = std::function<double(const std::vector<double>& x, int candidate)>;

CemResult cem_maximize(std::vector<double> mean, std::vector<double> stddev,
                       const std::vector<std::array<double, 2>>& bounds, const CemObjective& objective,
                       const CemOptions& options, const std::function<void(const CemIteration&)>& on_iteration = {});

}  // namespace set
