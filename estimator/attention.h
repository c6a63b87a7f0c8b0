#pragma once
// What an estimator that attends over a window of tokens (SET) looked at in its latest tick.
#include <span>
#include <vector>

namespace set {

// The attention weights of the last o_t query token (the row the estimate is read from), per
// block and head, as the latest update() computed them. Buffer sized once: (blocks, heads, 2H).
struct AttentionSnapshot {
  int blocks = 0, heads = 0;
  int capacity = 0;  // 2H columns per (block, head)
  int tokens = 0;    // tokens in the latest window (2n - 1: o_1, o'_1, ..., o_n); 0 before the first tick
  std::vector<float> weights;  // (blocks, heads, capacity); 0 at and past `tokens`

  // Weights of one head over the window's tokens (sums to 1; `tokens` long).
  std::span<const float> row(int block, int head) const {
    return {weights.data() + (static_cast<size_t>(block) * heads + head) * capacity, static_cast<size_t>(tokens)};
  }
};

}  // namespace set
