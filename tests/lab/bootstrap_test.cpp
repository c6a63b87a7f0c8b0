// Intervals over trials, on cases with known answers: an estimator against itself differs by
// nothing; a constant offset is worse with an interval that excludes 0; Newcombe's interval as
// published; the same seed gives the same intervals.
#include "engine/lab/evaluation/bootstrap.h"

#include <gtest/gtest.h>

#include "common/random.h"

namespace set {
namespace {

// Per-trial squared-error sums of an estimator whose error at each tick is noise (a trial's own
// scale) plus offset, for `trials` trials of 50 ticks.
std::vector<SquaredErrors> trials_of(int trials, double offset, uint64_t seed = 1) {
  std::vector<SquaredErrors> out(trials);
  Rng rng(seed);
  for (auto& t : out) {
    const double scale = rng.uniform(0.02, 0.06);
    for (int tick = 0; tick < 50; ++tick) {
      std::array<double, 4> truth{}, estimate{};
      for (int k = 0; k < 4; ++k) estimate[k] = scale * rng.normal() + offset;
      t.add(estimate, truth);
    }
  }
  return out;
}

TEST(Bootstrap, AnEstimatorAgainstACopyOfItselfShowsNoDifference) {
  const auto a = trials_of(40, 0.0);
  const PairedDifference d = paired_rmse_difference(a, a, {});
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(d.difference[k], 0.0);
    EXPECT_EQ(d.verdict[k], Verdict::NoDifference);
    EXPECT_EQ(d.interval[k].lo, 0.0);
    EXPECT_EQ(d.interval[k].hi, 0.0);
  }
}

TEST(Bootstrap, AConstantOffsetIsWorseWithAnIntervalThatExcludesZero) {
  const auto a = trials_of(40, 0.0, 3);
  auto b = trials_of(40, 0.03, 3);  // the same noise, plus 3 cm
  const PairedDifference ab = paired_rmse_difference(a, b, {});
  const PairedDifference ba = paired_rmse_difference(b, a, {});
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(ab.verdict[k], Verdict::Better) << k;
    EXPECT_LT(ab.interval[k].hi, 0.0);
    EXPECT_LE(ab.interval[k].lo, ab.difference[k]);
    EXPECT_GE(ab.interval[k].hi, ab.difference[k]);
    EXPECT_EQ(ba.verdict[k], Verdict::Worse) << k;
    EXPECT_GT(ba.interval[k].lo, 0.0);
  }
}

TEST(Bootstrap, TooFewTrialsGiveNoVerdictHoweverLargeTheDifference) {
  // One trial resamples to itself: its "interval" is a point. Below min_trials_for_verdict the
  // verdict is no difference; at it the 3 cm offset is found again.
  for (int n : {1, 2, 4}) {
    const PairedDifference d = paired_rmse_difference(trials_of(n, 0.0, 3), trials_of(n, 0.03, 3), {});
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(d.verdict[k], Verdict::NoDifference) << n << " trials, target " << k;
      EXPECT_LT(d.difference[k], 0.0) << "the point difference is still reported";
    }
  }
  const PairedDifference five = paired_rmse_difference(trials_of(5, 0.0, 3), trials_of(5, 0.03, 3), {});
  for (int k = 0; k < 4; ++k) EXPECT_EQ(five.verdict[k], Verdict::Better) << k;
}

TEST(Bootstrap, TwoDrawsOfTheSameEstimatorDifferAboutOneTimeInTwenty) {
  int different = 0, pairs = 100;
  BootstrapOptions fast;
  fast.resamples = 400;
  for (int i = 0; i < pairs; ++i) {
    const PairedDifference d = paired_rmse_difference(trials_of(30, 0.0, 1000 + 2 * i), trials_of(30, 0.0, 1001 + 2 * i), fast);
    different += d.verdict[0] != Verdict::NoDifference;
  }
  EXPECT_LE(different, 12) << "a 95 % interval should call about 5 of 100 equal pairs different";
}

TEST(Bootstrap, RmseIntervalsHoldThePointValueNarrowWithMoreTrialsAndRepeatForTheSeed) {
  const auto few = trials_of(20, 0.0), many = trials_of(800, 0.0);
  const auto point = [](const std::vector<SquaredErrors>& v) {
    SquaredErrors all;
    for (const auto& t : v) {
      for (int k = 0; k < 4; ++k) all.sum[k] += t.sum[k];
      all.ticks += t.ticks;
    }
    return all.rmse();
  };
  const auto a = rmse_intervals(few, {}), b = rmse_intervals(many, {});
  for (int k = 0; k < 4; ++k) {
    EXPECT_LT(a[k].lo, point(few)[k]);
    EXPECT_GT(a[k].hi, point(few)[k]);
    EXPECT_LT(b[k].hi - b[k].lo, 0.5 * (a[k].hi - a[k].lo)) << "40x the trials, about 1/6 the width";
  }
  const auto again = rmse_intervals(few, {});
  BootstrapOptions other;
  other.seed = 2;
  const auto reseeded = rmse_intervals(few, other);
  EXPECT_EQ(again[0].lo, a[0].lo);
  EXPECT_EQ(again[0].hi, a[0].hi);
  EXPECT_NE(reseeded[0].lo, a[0].lo);
  EXPECT_THROW(paired_rmse_difference(few, many, {}), std::invalid_argument);
}

TEST(Bootstrap, NewcombesIntervalMatchesThePublishedExample) {
  // Newcombe (1998), Statistics in Medicine 17:873-890, example (a): 56/70 - 48/80, method 10.
  const Interval d = newcombe_difference(56, 70, 48, 80);
  EXPECT_NEAR(d.lo, 0.0524, 5e-4);
  EXPECT_NEAR(d.hi, 0.3339, 5e-4);
  const Interval zero = newcombe_difference(10, 10, 10, 10);
  EXPECT_LT(zero.lo, 0.0);
  EXPECT_GT(zero.hi, 0.0);
}

}  // namespace
}  // namespace set
