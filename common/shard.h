#pragma once
// One of N shards of a run's trials (or episodes): shard I takes the items whose index is I modulo
// N, so every shard gets an even share, and each item keeps the seed it has in the unsharded run
// (seeds derive from the purpose, the seed and the item's index).
#include <string>
#include <vector>

namespace set {

struct Shard {
  int index = 0, count = 1;
  bool has(int item) const { return item % count == index; }
  std::vector<int> items(int n) const;  // this shard's items among 0..n-1, in order
  bool whole() const { return count == 1; }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }  // "2/4"
};

// "I/N" with 0 <= I < N <= 100000; throws std::invalid_argument saying what is wrong.
Shard parse_shard(const std::string& text);

}  // namespace set
