#pragma once
// What training and offline scoring read of a dataset (docs/formats.md, "Datasets"): its widths,
// its episodes (the first row of each, their tasks) and rows of o and o' on request. The in-memory
// Dataset (estimator/dataset.h) holds every row; DiskDataset (estimator/disk_dataset.h) holds only
// the episode index and reads the rows asked for from the files.
#include <cstdint>
#include <string>
#include <vector>

namespace set {

struct DatasetRows {
  int obs_dim = 47;
  int priv_dim = 4;
  std::vector<int64_t> episode_start;      // the first row of each episode: increasing, from 0
  std::vector<std::string> episode_tasks;  // one per episode

  DatasetRows() = default;
  DatasetRows(const DatasetRows&) = default;
  DatasetRows(DatasetRows&&) = default;
  DatasetRows& operator=(const DatasetRows&) = default;
  DatasetRows& operator=(DatasetRows&&) = default;
  virtual ~DatasetRows() = default;

  virtual int64_t rows() const = 0;
  // Rows [first, first + count) of o into obs (count x obs_dim) and of o' into priv (count x
  // priv_dim), row-major; either may be null. Throws FormatError naming the file for a row that
  // cannot be read.
  virtual void read_rows(int64_t first, int64_t count, float* obs, float* priv) const = 0;

  int episodes() const { return static_cast<int>(episode_start.size()); }
  int64_t episode_begin(int e) const { return episode_start[e]; }
  int64_t episode_end(int e) const { return e + 1 < episodes() ? episode_start[e + 1] : rows(); }
  int64_t episode_length(int e) const { return episode_end(e) - episode_begin(e); }
};

}  // namespace set
