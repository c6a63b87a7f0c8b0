#pragma once
// NumPy .npy files (format versions 1.0 and 2.0), C order, little-endian, as numpy.load reads them.
// Written: float32 2-D, int64 1-D, uint8 1-D and 2-D. Read: float32 (or float64 or uint8, converted)
// 2-D and int64 (or int32 or uint8) 1-D; and a file's header alone, for reading its rows on request
// (estimator/io/npy_rows.h).
#include <cstdint>
#include <filesystem>
#include <string>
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
void write_npy(const std::filesystem::path& file, const uint8_t* values, int64_t rows, int64_t cols);
void write_npy(const std::filesystem::path& file, const std::vector<uint8_t>& values);

// What a .npy header says: the dtype ('<f4', '<f8', '<i8', '<i4', '|u1'), the shape, where the data
// begins, and the bytes of one element (0 for another dtype).
struct NpyHeader {
  std::string descr;
  std::vector<int64_t> shape;
  int64_t data_begin = 0;
  int64_t element_size = 0;
};
// Reads only the header. Throws FormatError naming the file for a missing file, a bad magic or header.
NpyHeader read_npy_header(const std::filesystem::path& file);
// The header bytes write_npy puts before the data of an array of this dtype and shape (version 1.0,
// padded so that the data begins at a multiple of 64 bytes).
std::string npy_header_bytes(const std::string& descr, const std::vector<int64_t>& shape);
// The bytes of one element of a dtype npy.h knows; 0 for another.
int64_t npy_element_size(const std::string& descr);

// expected_cols < 0 accepts any width. Throws FormatError naming the file for a missing file,
// a bad magic or header, a wrong dtype or rank, a wrong width, data shorter or longer than the
// shape says, or a value that is not finite (naming its row and column).
NpyMatrix read_npy_matrix(const std::filesystem::path& file, int64_t expected_cols = -1);
std::vector<int64_t> read_npy_int64(const std::filesystem::path& file);

}  // namespace set
