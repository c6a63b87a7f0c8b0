// SetEstimator::attention(): the last o_t query's attention weights, per block and head, as
// the tick's own forward pass computed them (equal to the training forward's softmax), allocated
// once.
#include <gtest/gtest.h>

#include <numeric>

#include "estimator/set/set_forward.h"
#include "estimator/set/set_inference.h"
#include "malloc_counter.h"
#include "random_set_model.h"

using namespace set;

namespace {

SetModelFile small_model(int d, int heads, int blocks, int H, uint64_t seed) {
  return test::random_set_model(d, heads, blocks, H, seed, 0.3);
}

}  // namespace

TEST(SetAttention, SnapshotIsAllocatedOnceWithBlocksHeadsAndTwoHColumns) {
  SetEstimator est(small_model(16, 2, 3, 5, 1));
  const AttentionSnapshot& a = (*est.attention());
  EXPECT_EQ(a.blocks, 3);
  EXPECT_EQ(a.heads, 2);
  EXPECT_EQ(a.capacity, 10);
  EXPECT_EQ(a.tokens, 0);
  EXPECT_EQ(a.weights.size(), 3u * 2u * 10u);
}

TEST(SetAttention, EachHeadSumsToOneMasksTheFutureAndEqualsTheTrainingSoftmax) {
  const int H = 5, blocks = 3, heads = 4;
  SetModelFile m = small_model(32, heads, blocks, H, 7);
  SetEstimator est(m);
  Rng rng(11);
  std::vector<std::vector<float>> obs, out;
  const float* data = (*est.attention()).weights.data();
  for (int t = 0; t < 2 * H + 2; ++t) {  // while the window fills, then while it slides
    obs.emplace_back(kObsDim);
    for (float& v : obs.back()) v = static_cast<float>(rng.normal());
    out.emplace_back(kPrivDim);
    est.update_normalized(obs.back().data(), out.back().data());
    const AttentionSnapshot& a = (*est.attention());
    ASSERT_EQ(a.weights.data(), data) << "the buffer moved";
    const int n = std::min(t + 1, H);
    ASSERT_EQ(a.tokens, 2 * n - 1);
    // The training forward pass on the same window keeps every softmax row: (heads * 2n, 2n).
    const SetCache<double> cache = test::forward_on_window(m, obs, out, t, n);
    const int T2 = 2 * n, query = 2 * n - 2;  // the o_n token
    for (int l = 0; l < blocks; ++l)
      for (int h = 0; h < heads; ++h) {
        std::span<const float> row = a.row(l, h);
        ASSERT_EQ(row.size(), static_cast<size_t>(a.tokens));
        EXPECT_NEAR(std::accumulate(row.begin(), row.end(), 0.0), 1.0, 1e-5) << "tick " << t << " block " << l;
        const float* full = a.weights.data() + (static_cast<size_t>(l) * heads + h) * a.capacity;
        for (int j = a.tokens; j < a.capacity; ++j) EXPECT_EQ(full[j], 0.f) << "masked token " << j;
        for (int j = 0; j < a.tokens; ++j) {
          EXPECT_GE(row[j], 0.f);
          EXPECT_NEAR(row[j], cache.blocks[l].att(h * T2 + query, j), 1e-5)
              << "tick " << t << " block " << l << " head " << h << " token " << j;
        }
      }
  }
}

TEST(SetAttention, FilledPerTickWithoutAllocationAndClearedByReset) {
  SetEstimator est(small_model(64, 4, 6, 20, 3));
  EXPECT_EQ(test::allocations_over_updates(est, 25, 4), 0u);
  EXPECT_EQ((*est.attention()).tokens, 39);
  est.reset();
  EXPECT_EQ((*est.attention()).tokens, 0);
  for (float w : (*est.attention()).weights) EXPECT_EQ(w, 0.f);
}
