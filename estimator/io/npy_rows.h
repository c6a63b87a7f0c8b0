#pragma once
// A .npy file read or written a run of rows at a time, so that an array larger than memory passes
// through a small buffer: the reader keeps the file open and reads the rows asked for with pread
// (the kernel's page cache keeps what was read, not the process), the writer writes the header for
// the rows it is told of and then appends rows.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "estimator/io/npy.h"

namespace set {

class NpyRowReader {
 public:
  // Opens the file and checks its header: a 1-D (one column) or 2-D array of a dtype npy.h reads,
  // expected_cols columns (< 0: any), and exactly the data bytes the shape says. Throws FormatError
  // naming the file otherwise (a missing file, a bad header, a truncated or overlong file).
  explicit NpyRowReader(const std::filesystem::path& file, int64_t expected_cols = -1);
  NpyRowReader(NpyRowReader&& other) noexcept;
  NpyRowReader& operator=(NpyRowReader&& other) noexcept;
  NpyRowReader(const NpyRowReader&) = delete;
  NpyRowReader& operator=(const NpyRowReader&) = delete;
  ~NpyRowReader();

  const std::filesystem::path& file() const { return file_; }
  const std::string& descr() const { return header_.descr; }
  const NpyHeader& header() const { return header_; }
  int64_t rows() const { return rows_; }
  int64_t cols() const { return cols_; }
  int64_t row_bytes() const { return cols_ * header_.element_size; }

  // Rows [first, first + count) as stored: count * row_bytes() bytes. Throws FormatError naming the
  // file for rows outside the array or a failed read.
  void read_raw(int64_t first, int64_t count, void* out) const;
  // The same rows as float (float32 as it is; float64 and uint8 converted). Throws FormatError naming
  // the file, the row and the column for a value that is not finite.
  void read_floats(int64_t first, int64_t count, float* out) const;

 private:
  std::filesystem::path file_;
  NpyHeader header_;
  int64_t rows_ = 0, cols_ = 0;
  int fd_ = -1;
};

class NpyRowWriter {
 public:
  // Creates the file with the header of a rows x cols array of descr ('<f4', '<i8', '|u1', ...);
  // cols 0: a 1-D array of rows.
  NpyRowWriter(const std::filesystem::path& file, const std::string& descr, int64_t rows, int64_t cols);
  // Appends count rows of row_bytes() each.
  void append(const void* data, int64_t count);
  // Throws FormatError naming the file when the rows written are not the rows declared or a write failed.
  void close();
  int64_t row_bytes() const { return row_bytes_; }
  NpyRowWriter(const NpyRowWriter&) = delete;
  NpyRowWriter& operator=(const NpyRowWriter&) = delete;
  ~NpyRowWriter();  // closes the file without the check (an error path)

 private:
  std::filesystem::path file_;
  std::FILE* out_ = nullptr;
  int64_t rows_ = 0, written_ = 0, row_bytes_ = 0;
};

}  // namespace set
