#pragma once
// Intervals over trials: a seeded percentile bootstrap that resamples whole trials (ticks inside a
// trial are correlated, trials are independent), for an RMSE and for the paired difference of two
// estimators scored on the same trials; Newcombe's interval for a difference of two success rates.
#include <array>
#include <cstdint>
#include <vector>

#include "engine/lab/evaluation/trial_log.h"

namespace set {

struct Interval {
  double lo = 0, hi = 0;
};

struct BootstrapOptions {
  int resamples = 2000;
  uint64_t seed = 1;     // the same seed and trials give the same intervals
  double level = 0.95;
  // A paired verdict needs this many trials: below it a percentile bootstrap has too few distinct
  // resamples to mean anything (one trial gives a point), so the verdict is "no difference".
  int min_trials_for_verdict = 5;
};

// Each target's RMSE (sqrt of Σ squared error over Σ ticks of the trials drawn), 95 % interval.
std::array<Interval, 4> rmse_intervals(const std::vector<SquaredErrors>& trials, const BootstrapOptions& options);

// What the interval of a difference says: lower is better for an error, higher for a success rate.
enum class Verdict { Better, Worse, NoDifference };
const char* verdict_name(Verdict verdict);  // "better", "worse", "no difference"

// RMSE(a) − RMSE(b) per target over the same trials (a[i] and b[i] are trial i), each resample
// drawing one set of trials for both. Better: the interval lies below 0 (a's error is lower).
struct PairedDifference {
  std::array<double, 4> difference{};  // on all trials
  std::array<Interval, 4> interval;
  std::array<Verdict, 4> verdict{};
};
PairedDifference paired_rmse_difference(const std::vector<SquaredErrors>& a, const std::vector<SquaredErrors>& b,
                                        const BootstrapOptions& options);

// p_a − p_b for two independent success rates, Newcombe's hybrid score interval (95 %).
Interval newcombe_difference(int successes_a, int trials_a, int successes_b, int trials_b);

}  // namespace set
