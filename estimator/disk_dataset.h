#pragma once
// A dataset read from its files on request (docs/formats.md, "Datasets"): opening a directory reads
// meta.json (its top-level values, every list and object but episode_tasks skipped as it is read)
// and episode_start.npy, checks the headers and sizes of obs.npy and priv.npy and keeps them open;
// read_rows reads the rows asked for with pread. Several directories concatenate, their episodes in
// the order given (`train --data A,B`). What it holds is the episode index, whatever the number of
// rows: training reads every dataset this way (estimator/train/trainer.h).
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "estimator/dataset_rows.h"
#include "estimator/io/npy_rows.h"

namespace set {

class DiskDataset : public DatasetRows {
 public:
  // Appends the dataset in dir, its episodes after those already here, and returns meta.json's
  // top-level values other than lists and objects (the task, the driver, the hashes, the counts).
  // Throws FormatError naming the directory or the file for what load_dataset refuses (a missing
  // file or key, a wrong dtype, width or length, a truncated file, episode starts out of order),
  // and for dimensions that differ from the datasets already appended.
  nlohmann::json append(const std::filesystem::path& dir);

  int64_t rows() const override { return rows_; }
  // Throws FormatError naming the file, the row and the column for a value that is not finite.
  void read_rows(int64_t first, int64_t count, float* obs, float* priv) const override;

 private:
  struct Part {
    NpyRowReader obs, priv;
    int64_t first_row = 0;
  };
  std::vector<Part> parts_;
  int64_t rows_ = 0;
};

// meta.json of a dataset directory with every top-level list and object skipped as it is read,
// except the keys named in keep. Throws FormatError naming the file when it is missing or bad.
nlohmann::json read_dataset_meta_scalars(const std::filesystem::path& dir, const std::vector<std::string>& keep);

}  // namespace set
