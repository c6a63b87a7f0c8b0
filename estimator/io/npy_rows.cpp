#include "estimator/io/npy_rows.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

namespace set {

NpyRowReader::NpyRowReader(const std::filesystem::path& file, int64_t expected_cols) : file_(file) {
  const std::string name = file.string();
  header_ = read_npy_header(file);
  if (header_.element_size == 0)
    throw FormatError(name + ": dtype '" + header_.descr + "' is not one of '<f4', '<f8', '<i8', '<i4', '|u1'");
  if (header_.shape.size() == 1) {
    rows_ = header_.shape[0];
    cols_ = 1;
  } else if (header_.shape.size() == 2) {
    rows_ = header_.shape[0];
    cols_ = header_.shape[1];
  } else {
    throw FormatError(name + ": expected a 1-D or 2-D array, got " + std::to_string(header_.shape.size()) + "-D");
  }
  if (rows_ > (int64_t{1} << 40) || cols_ > (int64_t{1} << 20)) throw FormatError(name + ": implausible shape");
  if (expected_cols >= 0 && cols_ != expected_cols)
    throw FormatError(name + ": has " + std::to_string(cols_) + " columns, expected " + std::to_string(expected_cols));
  fd_ = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw FormatError(name + ": cannot open the .npy file: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw FormatError(name + ": cannot stat the .npy file");
  }
  const int64_t need = rows_ * row_bytes(), have = static_cast<int64_t>(st.st_size) - header_.data_begin;
  if (have != need) {
    ::close(fd_);
    fd_ = -1;
    throw FormatError(name + ": " + (have < need ? "truncated" : "trailing bytes after the") + " .npy data: " +
                      std::to_string(need) + " bytes expected from the shape, " + std::to_string(have) + " present");
  }
}

NpyRowReader::NpyRowReader(NpyRowReader&& other) noexcept
    : file_(std::move(other.file_)),
      header_(std::move(other.header_)),
      rows_(other.rows_),
      cols_(other.cols_),
      fd_(std::exchange(other.fd_, -1)) {}

NpyRowReader& NpyRowReader::operator=(NpyRowReader&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    file_ = std::move(other.file_);
    header_ = std::move(other.header_);
    rows_ = other.rows_;
    cols_ = other.cols_;
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

NpyRowReader::~NpyRowReader() {
  if (fd_ >= 0) ::close(fd_);
}

void NpyRowReader::read_raw(int64_t first, int64_t count, void* out) const {
  if (first < 0 || count < 0 || first + count > rows_)
    throw FormatError(file_.string() + ": rows [" + std::to_string(first) + ", " + std::to_string(first + count) +
                      ") are outside its " + std::to_string(rows_) + " rows");
  char* dst = static_cast<char*>(out);
  int64_t left = count * row_bytes(), at = header_.data_begin + first * row_bytes();
  while (left > 0) {
    const ssize_t n = ::pread(fd_, dst, static_cast<size_t>(left), static_cast<off_t>(at));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw FormatError(
          file_.string() + ": read failed at byte " + std::to_string(at) +
          (n == 0 ? " (the file is shorter than when it was opened)" : ": " + std::string(std::strerror(errno))));
    dst += n;
    at += n;
    left -= n;
  }
}

void NpyRowReader::read_floats(int64_t first, int64_t count, float* out) const {
  const size_t n = static_cast<size_t>(count * cols_);
  if (header_.descr == "<f4") {
    read_raw(first, count, out);
  } else if (header_.descr == "<f8" || header_.descr == "|u1") {
    std::vector<char> raw(static_cast<size_t>(count * row_bytes()));
    read_raw(first, count, raw.data());
    for (size_t i = 0; i < n; ++i) {
      if (header_.descr == "|u1") {
        out[i] = static_cast<unsigned char>(raw[i]);
      } else {
        double v;
        std::memcpy(&v, raw.data() + 8 * i, 8);
        out[i] = static_cast<float>(v);
      }
    }
  } else {
    throw FormatError(file_.string() + ": dtype '" + header_.descr +
                      "', expected float32 ('<f4'), float64 ('<f8') or uint8 ('|u1')");
  }
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(out[i]))
      throw FormatError(file_.string() + ": row " + std::to_string(first + static_cast<int64_t>(i) / cols_) +
                        ", column " + std::to_string(static_cast<int64_t>(i) % cols_) + " is not finite (" +
                        std::to_string(out[i]) + ")");
}

NpyRowWriter::NpyRowWriter(const std::filesystem::path& file, const std::string& descr, int64_t rows, int64_t cols)
    : file_(file), rows_(rows) {
  const std::vector<int64_t> shape = cols > 0 ? std::vector<int64_t>{rows, cols} : std::vector<int64_t>{rows};
  const std::string header = npy_header_bytes(descr, shape);
  row_bytes_ = (cols > 0 ? cols : 1) * npy_element_size(descr);
  if (row_bytes_ == 0) throw FormatError(file.string() + ": cannot write dtype '" + descr + "'");
  out_ = std::fopen(file.c_str(), "wb");
  if (!out_) throw FormatError(file.string() + ": cannot write the .npy file");
  if (std::fwrite(header.data(), 1, header.size(), out_) != header.size())
    throw FormatError(file.string() + ": write failed (disk full?)");
}

void NpyRowWriter::append(const void* data, int64_t count) {
  const size_t bytes = static_cast<size_t>(count * row_bytes_);
  if (written_ + count > rows_)
    throw FormatError(file_.string() + ": more rows written than the " + std::to_string(rows_) + " declared");
  if (bytes > 0 && std::fwrite(data, 1, bytes, out_) != bytes)
    throw FormatError(file_.string() + ": write failed (disk full?)");
  written_ += count;
}

void NpyRowWriter::close() {
  if (!out_) return;
  const bool failed = std::fclose(out_) != 0;
  out_ = nullptr;
  if (failed) throw FormatError(file_.string() + ": write failed (disk full?)");
  if (written_ != rows_)
    throw FormatError(file_.string() + ": " + std::to_string(written_) + " rows written, " + std::to_string(rows_) +
                      " declared");
}

NpyRowWriter::~NpyRowWriter() {
  if (out_) std::fclose(out_);
}

}  // namespace set
