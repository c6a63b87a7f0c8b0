// The one alias rule for estimator names (index_of_estimator): the name itself, else a bare learned
// kind finds its ":all" variant and an ":all" variant its bare kind; nothing else matches.
#include <gtest/gtest.h>

#include "engine/robot/estimator_factory.h"

namespace set {
namespace {

TEST(EstimatorNames, ABareLearnedKindFindsItsAllVariantAndBack) {
  const std::vector<std::string> loaded = {"truth", "none", "kf", "set:all", "set-tf:all", "mlp:walk", "mlp"};
  EXPECT_EQ(index_of_estimator(loaded, "truth"), 0);
  EXPECT_EQ(index_of_estimator(loaded, "set"), 3);
  EXPECT_EQ(index_of_estimator(loaded, "set-tf"), 4);
  EXPECT_EQ(index_of_estimator(loaded, "mlp"), 6) << "the name itself comes first";
  EXPECT_EQ(index_of_estimator(loaded, "mlp:all"), 6) << "an :all variant finds its bare kind";
  EXPECT_EQ(index_of_estimator(loaded, "mlp:walk"), 5);
}

TEST(EstimatorNames, NothingElseMatches) {
  const std::vector<std::string> loaded = {"truth", "set:walk", "kf"};
  EXPECT_EQ(index_of_estimator(loaded, "set"), -1) << "a bare kind means :all, not any variant";
  EXPECT_EQ(index_of_estimator(loaded, "kf:all"), -1) << "kf has no variants";
  EXPECT_EQ(index_of_estimator(loaded, "truth:all"), -1);
  EXPECT_EQ(index_of_estimator(loaded, ":all"), -1);
  EXPECT_EQ(index_of_estimator(loaded, ""), -1);
  EXPECT_EQ(index_of_estimator({}, "set"), -1);
}

}  // namespace
}  // namespace set
