#include "engine/lab/scaling/study_draw.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "common/random.h"

namespace set {

std::vector<int> StudyDraw::training(int n) const {
  if (n < 0 || n > static_cast<int>(pool.size()))
    throw std::invalid_argument(std::to_string(n) + " training episodes asked for, the pool holds " +
                                std::to_string(pool.size()));
  std::vector<int> episodes(pool.begin(), pool.begin() + n);
  std::sort(episodes.begin(), episodes.end());
  return episodes;
}

StudyDraw draw_study_episodes(int episodes, int test, uint64_t seed) {
  if (test < 1 || test >= episodes)
    throw std::invalid_argument(std::to_string(test) + " test episodes of " + std::to_string(episodes) +
                                ": at least 1 and fewer than the episodes");
  std::vector<int> order(episodes);
  std::iota(order.begin(), order.end(), 0);
  Rng rng(derive_seed("scaling-episodes", seed, 0));
  for (int i = episodes - 1; i > 0; --i) std::swap(order[i], order[rng.index(i + 1)]);
  StudyDraw draw;
  draw.test.assign(order.begin(), order.begin() + test);
  std::sort(draw.test.begin(), draw.test.end());
  draw.pool.assign(order.begin() + test, order.end());
  return draw;
}

int default_test_episodes(int episodes) { return std::clamp(static_cast<int>(std::lround(0.1 * episodes)), 1, 200); }

Dataset dataset_of_episodes(const DatasetRows& data, const std::vector<int>& episodes) {
  Dataset out;
  out.obs_dim = data.obs_dim;
  out.priv_dim = data.priv_dim;
  int64_t rows = 0;
  for (int e : episodes) rows += data.episode_length(e);
  out.obs.resize(static_cast<size_t>(rows) * data.obs_dim);
  out.priv.resize(static_cast<size_t>(rows) * data.priv_dim);
  int64_t at = 0;
  for (int e : episodes) {
    out.episode_start.push_back(at);
    out.episode_tasks.push_back(data.episode_tasks[e]);
    data.read_rows(data.episode_begin(e), data.episode_length(e), out.obs.data() + at * data.obs_dim,
                   out.priv.data() + at * data.priv_dim);
    at += data.episode_length(e);
  }
  return out;
}

}  // namespace set
