#include "engine/lab/evaluation/bootstrap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/random.h"
#include "engine/lab/evaluation/wilson.h"

namespace set {

namespace {

// The RMSE over the trials at indices (a trial drawn twice counts twice).
std::array<double, 4> rmse_of(const std::vector<SquaredErrors>& trials, const std::vector<size_t>& indices) {
  SquaredErrors total;
  for (size_t i : indices) total.add(trials[i]);
  return total.rmse();
}

std::vector<size_t> all(size_t n) {
  std::vector<size_t> indices(n);
  for (size_t i = 0; i < n; ++i) indices[i] = i;
  return indices;
}

// The percentile interval of samples (sorted in place).
Interval percentiles(std::vector<double>& samples, double level) {
  std::sort(samples.begin(), samples.end());
  const double tail = (1 - level) / 2;
  const auto at = [&](double q) {
    const double x = q * static_cast<double>(samples.size() - 1);
    const size_t i = static_cast<size_t>(std::floor(x));
    const double f = x - static_cast<double>(i);
    return i + 1 < samples.size() ? samples[i] * (1 - f) + samples[i + 1] * f : samples[i];
  };
  return {at(tail), at(1 - tail)};
}

void check(const BootstrapOptions& o) {
  if (o.resamples < 10) throw std::invalid_argument("bootstrap: at least 10 resamples");
  if (!(o.level > 0 && o.level < 1)) throw std::invalid_argument("bootstrap: the level must be in (0, 1)");
}

// Calls draw(indices) for each resample: n trial indices drawn with replacement.
template <typename Draw>
void resample(size_t n, const BootstrapOptions& o, Draw draw) {
  Rng rng(derive_seed("bootstrap", o.seed, n));
  std::vector<size_t> indices(n);
  for (int r = 0; r < o.resamples; ++r) {
    for (auto& i : indices) i = static_cast<size_t>(rng.next() % n);
    draw(indices);
  }
}

}  // namespace

const char* verdict_name(Verdict verdict) {
  return verdict == Verdict::Better ? "better" : verdict == Verdict::Worse ? "worse" : "no difference";
}

std::array<Interval, 4> rmse_intervals(const std::vector<SquaredErrors>& trials, const BootstrapOptions& options) {
  check(options);
  std::array<Interval, 4> out{};
  if (trials.empty()) return out;
  std::array<std::vector<double>, 4> samples;
  resample(trials.size(), options, [&](const std::vector<size_t>& indices) {
    const auto r = rmse_of(trials, indices);
    for (int k = 0; k < 4; ++k) samples[k].push_back(r[k]);
  });
  for (int k = 0; k < 4; ++k) out[k] = percentiles(samples[k], options.level);
  return out;
}

PairedDifference paired_rmse_difference(const std::vector<SquaredErrors>& a, const std::vector<SquaredErrors>& b,
                                        const BootstrapOptions& options) {
  check(options);
  if (a.size() != b.size()) throw std::invalid_argument("paired bootstrap: the two estimators need the same trials");
  PairedDifference d;
  if (a.empty()) {
    d.verdict.fill(Verdict::NoDifference);
    return d;
  }
  const auto ra = rmse_of(a, all(a.size())), rb = rmse_of(b, all(b.size()));
  for (int k = 0; k < 4; ++k) d.difference[k] = ra[k] - rb[k];
  std::array<std::vector<double>, 4> samples;
  resample(a.size(), options, [&](const std::vector<size_t>& indices) {
    const auto x = rmse_of(a, indices), y = rmse_of(b, indices);
    for (int k = 0; k < 4; ++k) samples[k].push_back(x[k] - y[k]);
  });
  const bool enough = static_cast<int>(a.size()) >= options.min_trials_for_verdict;
  for (int k = 0; k < 4; ++k) {
    d.interval[k] = percentiles(samples[k], options.level);
    d.verdict[k] = !enough                ? Verdict::NoDifference
                   : d.interval[k].hi < 0 ? Verdict::Better
                   : d.interval[k].lo > 0 ? Verdict::Worse
                                          : Verdict::NoDifference;
  }
  return d;
}

Interval newcombe_difference(int successes_a, int trials_a, int successes_b, int trials_b) {
  const double pa = trials_a ? static_cast<double>(successes_a) / trials_a : 0;
  const double pb = trials_b ? static_cast<double>(successes_b) / trials_b : 0;
  const auto [la, ua] = wilson_interval(successes_a, trials_a);
  const auto [lb, ub] = wilson_interval(successes_b, trials_b);
  const double d = pa - pb;
  return {d - std::sqrt((pa - la) * (pa - la) + (ub - pb) * (ub - pb)),
          d + std::sqrt((ua - pa) * (ua - pa) + (pb - lb) * (pb - lb))};
}

}  // namespace set
