#include "common/shard.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace set {
namespace {

TEST(Shard, EveryItemFallsInExactlyOneShardAndTheSharesAreEven) {
  const int n = 4, items = 103;
  std::vector<int> taken(items, 0), per_shard(n, 0);
  for (int i = 0; i < n; ++i) {
    const Shard s = parse_shard(std::to_string(i) + "/" + std::to_string(n));
    EXPECT_EQ(s.text(), std::to_string(i) + "/4");
    for (int item = 0; item < items; ++item)
      if (s.has(item)) ++taken[item], ++per_shard[i];
  }
  for (int t : taken) EXPECT_EQ(t, 1);
  for (int i = 0; i < n; ++i) {  // items() lists exactly the items has() takes
    std::vector<int> expected;
    for (int item = 0; item < items; ++item)
      if (Shard{i, n}.has(item)) expected.push_back(item);
    EXPECT_EQ(Shard({i, n}).items(items), expected) << i;
  }
  for (int c : per_shard) EXPECT_NEAR(c, items / n, 1);
  EXPECT_TRUE(parse_shard("0/1").whole());
}

TEST(Shard, BadShardsAreRefusedSayingWhy) {
  for (const char* bad : {"", "4", "4/4", "5/4", "-1/4", "1/0", "a/b", "1/4/2", "0/1000000", " 1/4"}) {
    EXPECT_THROW(parse_shard(bad), std::invalid_argument) << bad;
  }
  try {
    parse_shard("4/4");
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "shard '4/4': I must be below N (shards count from 0)");
  }
}

}  // namespace
}  // namespace set
