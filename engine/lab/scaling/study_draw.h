#pragma once
// The episodes of a data-scaling study: one seeded shuffle of every episode of the data, its first
// `test` episodes held out for scoring at every size, the rest the training pool in draw order, so
// that the n episodes a size trains on are the first n of the pool: every smaller size's episodes
// are a subset of every larger size's, and none is ever a test episode.
#include <cstdint>
#include <vector>

#include "estimator/dataset.h"

namespace set {

struct StudyDraw {
  std::vector<int> test;  // held-out episodes, ascending
  std::vector<int> pool;  // the other episodes, in draw order
  // The first n episodes of the pool, ascending. Throws std::invalid_argument when n is more than
  // the pool holds.
  std::vector<int> training(int n) const;
};

// A shuffle seeded by derive_seed("scaling-episodes", seed, 0). Throws std::invalid_argument when
// test is not in [1, episodes - 1].
StudyDraw draw_study_episodes(int episodes, int test, uint64_t seed);

// The held-out count when none is given: a tenth of the episodes, at least 1, at most 200.
int default_test_episodes(int episodes);

// The rows of the given episodes (in that order) as a dataset of their own: obs, priv, episode
// starts and tasks; meta is left empty.
Dataset dataset_of_episodes(const DatasetRows& data, const std::vector<int>& episodes);

}  // namespace set
