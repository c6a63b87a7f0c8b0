#include "engine/lab/tuning/cem.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/random.h"
#include "engine/lab/evaluation/trials.h"

namespace set {

CemResult cem_maximize(std::vector<double> mean, std::vector<double> stddev,
                       const std::vector<std::array<double, 2>>& bounds, const CemObjective& objective,
                       const CemOptions& options, const std::function<void(const CemIteration&)>& on_iteration) {
  const size_t dim = mean.size();
  Rng rng(derive_seed("cem", options.seed, 0));
  CemResult result;
  for (int it = 0; it < options.iterations; ++it) {
    std::vector<std::vector<double>> candidates(options.population, std::vector<double>(dim));
    for (int c = 0; c < options.population; ++c)
      for (size_t i = 0; i < dim; ++i) {
        double x = (it == 0 && c == 0) ? mean[i] : mean[i] + stddev[i] * rng.normal();  // keep the start point
        candidates[c][i] = std::clamp(x, bounds[i][0], bounds[i][1]);
      }
    std::vector<double> scores(options.population);
    parallel_for(options.population, options.threads,
                 [&](int c) { scores[c] = objective(candidates[c], it * options.population + c); });
    std::vector<int> order(options.population);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return scores[a] > scores[b]; });
    if (scores[order[0]] > result.best_score) {
      result.best_score = scores[order[0]];
      result.best = candidates[order[0]];
    }
    const int elites = std::min(options.elites, options.population);
    CemIteration info{it, scores[order[0]], 0, result.best_score};
    for (size_t i = 0; i < dim; ++i) {
      double m = 0, v = 0;
      for (int e = 0; e < elites; ++e) m += candidates[order[e]][i] / elites;
      for (int e = 0; e < elites; ++e) v += (candidates[order[e]][i] - m) * (candidates[order[e]][i] - m) / elites;
      mean[i] = m;
      stddev[i] = std::max(std::sqrt(v), options.min_std_fraction * (bounds[i][1] - bounds[i][0]));
    }
    for (int e = 0; e < elites; ++e) info.elite_mean += scores[order[e]] / elites;
    result.history.push_back(info);
    if (on_iteration) on_iteration(info);
  }
  return result;
}

}  // namespace set
