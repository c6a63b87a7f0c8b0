#pragma once
// A dataset directory, one row per estimator tick (docs/formats.md, "Datasets"):
//   meta.json          {"obs_dim": 47, "priv_dim": 4, "rows": N, "episode_tasks": ["walk", ...], ...}
//                      plus whatever the collector records (rates, seeds, noise, git revision),
//                      kept as it is in Dataset::meta.
//   obs.npy            N x 47 float32, o in Observation's order (estimator/types.h)
//   priv.npy           N x 4  float32, o' = (h, vx, vy, vz)
//   episode_start.npy  int64, the first row of each episode, increasing, starting at 0
// Dataset holds every row in memory; training reads datasets from disk (estimator/disk_dataset.h)
// through the same DatasetRows.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimator/dataset_rows.h"
#include "estimator/io/format_error.h"

namespace set {

struct Dataset : DatasetRows {
  std::vector<float> obs;    // rows x obs_dim, row-major
  std::vector<float> priv;   // rows x priv_dim
  nlohmann::json meta = nlohmann::json::object();

  int64_t rows() const override { return static_cast<int64_t>(obs.size()) / obs_dim; }
  void read_rows(int64_t first, int64_t count, float* obs_out, float* priv_out) const override;
  const float* obs_row(int64_t r) const { return obs.data() + r * obs_dim; }
  const float* priv_row(int64_t r) const { return priv.data() + r * priv_dim; }

  // Throws FormatError (naming `where`) when sizes, episode starts or tasks are inconsistent.
  void validate(const std::string& where) const;
};

// Throws FormatError (naming `where`) unless starts begins with 0 (when there are rows), increases
// inside [1, rows) and has one entry per task.
void check_episode_index(const std::string& where, const std::vector<int64_t>& starts, size_t tasks, int64_t rows);

// Throws FormatError naming the directory or file for a missing array, a wrong shape, a bad meta.json.
Dataset load_dataset(const std::filesystem::path& dir);
// Creates the directory; fills obs_dim, priv_dim, rows and episode_tasks into meta.json.
void save_dataset(const std::filesystem::path& dir, const Dataset& data);
// Writes dir/meta.json as save_dataset does: meta with obs_dim, priv_dim, rows and episode_tasks filled in.
void write_dataset_meta(const std::filesystem::path& dir, nlohmann::json meta, int obs_dim, int priv_dim, int64_t rows,
                        const std::vector<std::string>& episode_tasks);

// Episodes (indices) of each split, chosen by a seeded shuffle: the same seed gives the same split.
struct DatasetSplit {
  std::vector<int> train, val, test;
};
// At least one training episode; val/test get at least one episode each when their fraction is > 0
// and there are enough episodes (>= 3).
DatasetSplit split_by_episode(const DatasetRows& data, double val_fraction, double test_fraction, uint64_t seed);

// Per-dimension mean and standard deviation of inputs and targets.
struct Normalization {
  std::vector<float> obs_mean, obs_std;    // obs_dim
  std::vector<float> priv_mean, priv_std;  // priv_dim
  // Inputs the model never sees: their normalized value is 0 in training and at inference (the leak
  // check's SET without the cmd inputs). Stored as "ignored_obs"; absent = none.
  std::vector<int> ignored_obs;

  // o[k] as the model sees it.
  float obs(int k, double x) const {
    for (int i : ignored_obs)
      if (i == k) return 0.0f;
    return static_cast<float>((x - obs_mean[k]) / obs_std[k]);
  }
  // o'[k] as the model sees it, computed in x's precision (float in training, double at a tick).
  template <typename S>
  float priv(int k, S x) const {
    return static_cast<float>((x - priv_mean[k]) / priv_std[k]);
  }
  // The model's normalized o'[k] back in physical units.
  double priv_value(int k, float z) const { return z * static_cast<double>(priv_std[k]) + priv_mean[k]; }

  nlohmann::json to_json() const;
  // Throws FormatError naming `where` for missing keys or wrong lengths.
  static Normalization from_json(const nlohmann::json& j, int obs_dim, int priv_dim, const std::string& where);
};
// Statistics over the rows of the given episodes only (the training split), read one episode at a
// time in two passes (the mean, then the squared deviations from it): the same numbers for a
// dataset in memory and on disk. A dimension that does not vary (std < 1e-6, e.g. the jump signal
// in walking data) gets std 1 so it passes unscaled.
Normalization compute_normalization(const DatasetRows& data, const std::vector<int>& episodes);

}  // namespace set
