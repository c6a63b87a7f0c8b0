#pragma once
// NumPy .npy files (format versions 1.0 and 2.0), C order, little-endian, as numpy.load reads them.
// Written: float32 2-D and int64 1-D. Read: float32 (or float64, converted) 2-D and int64 (or int32) 1-D.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "estimator/io/format_error.h"

namespace set {

// Row-major rows x cols float matrix as stored in a .npy file.
struct NpyMatrix {
  int64_t rows = 0;
  int64_t cols = 0;
  std::vector<float> values;  // rows * cols
};

void write_npy(const std::filesystem::path& file, const float* values, int64_t rows, int64_t cols);
void write_npy(const std::filesystem::path& file, const std::vector<int64_t>& values);

// expected_cols < 0 accepts any width. Throws FormatError naming the file for a missing file,
// a bad magic or header, a wrong dtype or rank, a wrong width, data shorter or longer than the
// shape says, or a value that is not finite (naming its row and column).
NpyMatrix read_npy_matrix(const std::filesystem::path& file, int64_t expected_cols = -1);
std::vector<int64_t> read_npy_int64(const std::filesystem::path& file);

}  // namespace set
