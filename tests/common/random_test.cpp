#include <gtest/gtest.h>

#include <set>

#include "common/random.h"

namespace set {

TEST(Seeds, DerivedSeedsDependOnPurposeSeedAndIndex) {
  EXPECT_EQ(derive_seed("collect", 1, 0), derive_seed("collect", 1, 0));
  std::set<uint64_t> seen;
  for (const char* purpose : {"collect", "eval", "tune"})
    for (uint64_t seed = 0; seed < 10; ++seed)
      for (uint64_t index = 0; index < 100; ++index) seen.insert(derive_seed(purpose, seed, index));
  EXPECT_EQ(seen.size(), 3u * 10u * 100u);
}

TEST(Rng, UniformStaysInRangeWithTheRightMean) {
  Rng rng(3);
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    double x = rng.uniform(-2, 4);
    ASSERT_GE(x, -2);
    ASSERT_LT(x, 4);
    sum += x;
  }
  EXPECT_NEAR(sum / 100000, 1.0, 0.03);
}

TEST(Rng, NormalHasUnitVariance) {
  Rng rng(9);
  double s = 0, s2 = 0;
  for (int i = 0; i < 100000; ++i) {
    double x = rng.normal();
    s += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s / 1e5, 0.0, 0.02);
  EXPECT_NEAR(s2 / 1e5, 1.0, 0.02);
}

}  // namespace set
