#include "estimator/io/npy.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

namespace set {

static_assert(std::endian::native == std::endian::little, ".npy files are written little-endian");

namespace {

const char kMagic[] = "\x93NUMPY";

std::string header_bytes(const std::string& dict) {
  // Version 1.0: magic(6) version(2) u16 header length, header padded with spaces and ended by
  // '\n' so the data starts at a multiple of 64 bytes.
  std::string header = dict;
  while ((10 + header.size() + 1) % 64 != 0) header.push_back(' ');
  header.push_back('\n');
  std::string out(kMagic, 6);
  out.push_back(1);
  out.push_back(0);
  const uint16_t len = static_cast<uint16_t>(header.size());
  out.append(reinterpret_cast<const char*>(&len), 2);
  return out + header;
}

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string text = "(";
  for (size_t i = 0; i < shape.size(); ++i) text += (i ? ", " : "") + std::to_string(shape[i]);
  return text + (shape.size() == 1 ? ",)" : ")");
}

void write_with_header(const std::filesystem::path& file, const std::string& descr, const std::vector<int64_t>& shape,
                       const void* data, size_t bytes) {
  const std::string header = npy_header_bytes(descr, shape);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw FormatError(file.string() + ": cannot write the .npy file");
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  if (!out) throw FormatError(file.string() + ": write failed (disk full?)");
}

size_t element_size(const std::string& descr) {
  if (descr == "|u1") return 1;
  if (descr == "<f4" || descr == "<i4") return 4;
  if (descr == "<f8" || descr == "<i8") return 8;
  return 0;
}

// The header of a file whose first bytes are b (at least the header; the whole file when the caller
// read it all).
NpyHeader parse_header(const std::string& name, const std::string& b) {
  if (b.size() < 10 || b.compare(0, 6, kMagic, 6) != 0) throw FormatError(name + ": not a .npy file (bad magic)");
  size_t header_len = 0, header_begin = 0;
  if (b[6] == 1) {
    header_len = static_cast<unsigned char>(b[8]) | (static_cast<unsigned char>(b[9]) << 8);
    header_begin = 10;
  } else if (b[6] == 2 || b[6] == 3) {
    if (b.size() < 12) throw FormatError(name + ": truncated .npy header");
    uint32_t n = 0;
    std::memcpy(&n, b.data() + 8, 4);
    header_len = n;
    header_begin = 12;
  } else {
    throw FormatError(name + ": unsupported .npy version " + std::to_string(static_cast<int>(b[6])));
  }
  if (header_begin + header_len > b.size()) throw FormatError(name + ": truncated .npy header");
  const std::string header = b.substr(header_begin, header_len);
  NpyHeader p;
  p.data_begin = static_cast<int64_t>(header_begin + header_len);
  auto bad = [&](const std::string& what) { return FormatError(name + ": bad .npy header (" + what + "): " + header); };

  auto descr_at = header.find("'descr'");
  if (descr_at == std::string::npos) throw bad("no 'descr'");
  auto q1 = header.find('\'', header.find(':', descr_at) + 1);
  auto q2 = q1 == std::string::npos ? q1 : header.find('\'', q1 + 1);
  if (q2 == std::string::npos) throw bad("unreadable 'descr'");
  p.descr = header.substr(q1 + 1, q2 - q1 - 1);
  p.element_size = static_cast<int64_t>(element_size(p.descr));

  auto fortran_at = header.find("'fortran_order'");
  if (fortran_at == std::string::npos) throw bad("no 'fortran_order'");
  auto colon = header.find(':', fortran_at);
  if (colon == std::string::npos || header.find("False", colon) != header.find_first_not_of(' ', colon + 1))
    throw FormatError(name + ": Fortran-order arrays are not supported (save with C order)");

  auto shape_at = header.find("'shape'");
  if (shape_at == std::string::npos) throw bad("no 'shape'");
  auto open = header.find('(', shape_at), close = header.find(')', shape_at);
  if (open == std::string::npos || close == std::string::npos || close < open) throw bad("unreadable 'shape'");
  std::string dims = header.substr(open + 1, close - open - 1);
  std::stringstream ds(dims);
  std::string item;
  while (std::getline(ds, item, ',')) {
    auto first = item.find_first_not_of(' ');
    if (first == std::string::npos) continue;
    try {
      size_t used = 0;
      long long v = std::stoll(item.substr(first), &used);
      if (v < 0) throw bad("negative dimension");
      p.shape.push_back(v);
    } catch (const std::logic_error&) {
      throw bad("non-integer dimension '" + item + "'");
    }
  }
  return p;
}

struct Parsed {
  NpyHeader header;
  std::string bytes;  // the whole file
};

Parsed parse(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FormatError(name + ": cannot open the .npy file (missing?)");
  std::ostringstream s;
  s << in.rdbuf();
  Parsed p;
  p.bytes = s.str();
  p.header = parse_header(name, p.bytes);
  return p;
}

void check_size(const std::filesystem::path& file, const Parsed& p, size_t count) {
  size_t need = count * element_size(p.header.descr);
  size_t have = p.bytes.size() - static_cast<size_t>(p.header.data_begin);
  if (have != need)
    throw FormatError(file.string() + ": " + (have < need ? "truncated" : "trailing bytes after the") + " .npy data: " +
                      std::to_string(need) + " bytes expected from the shape, " + std::to_string(have) + " present");
}

}  // namespace

int64_t npy_element_size(const std::string& descr) { return static_cast<int64_t>(element_size(descr)); }

std::string npy_header_bytes(const std::string& descr, const std::vector<int64_t>& shape) {
  return header_bytes("{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape_text(shape) + ", }");
}

NpyHeader read_npy_header(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FormatError(name + ": cannot open the .npy file (missing?)");
  std::string b(12, '\0');
  in.read(b.data(), 12);
  b.resize(static_cast<size_t>(in.gcount()));
  if (b.size() < 10 || b.compare(0, 6, kMagic, 6) != 0) throw FormatError(name + ": not a .npy file (bad magic)");
  size_t header_len = 0, header_begin = 10;
  if (b[6] == 1) {
    header_len = static_cast<unsigned char>(b[8]) | (static_cast<unsigned char>(b[9]) << 8);
  } else if (b.size() == 12) {
    uint32_t n = 0;
    std::memcpy(&n, b.data() + 8, 4);
    header_len = n;
    header_begin = 12;
  }
  if (header_len > (1u << 20))
    throw FormatError(name + ": implausible .npy header length " + std::to_string(header_len));
  const size_t have = b.size();
  b.resize(header_begin + header_len);
  if (b.size() > have) {
    in.read(b.data() + have, static_cast<std::streamsize>(b.size() - have));
    b.resize(have + static_cast<size_t>(in.gcount()));
  }
  return parse_header(name, b);
}

void write_npy(const std::filesystem::path& file, const float* values, int64_t rows, int64_t cols) {
  write_with_header(file, "<f4", {rows, cols}, values, static_cast<size_t>(rows * cols) * sizeof(float));
}

void write_npy(const std::filesystem::path& file, const std::vector<int64_t>& values) {
  write_with_header(file, "<i8", {static_cast<int64_t>(values.size())}, values.data(), values.size() * sizeof(int64_t));
}

void write_npy(const std::filesystem::path& file, const uint8_t* values, int64_t rows, int64_t cols) {
  write_with_header(file, "|u1", {rows, cols}, values, static_cast<size_t>(rows * cols));
}

void write_npy(const std::filesystem::path& file, const std::vector<uint8_t>& values) {
  write_with_header(file, "|u1", {static_cast<int64_t>(values.size())}, values.data(), values.size());
}

NpyMatrix read_npy_matrix(const std::filesystem::path& file, int64_t expected_cols) {
  Parsed p = parse(file);
  const NpyHeader& h = p.header;
  if (h.descr != "<f4" && h.descr != "<f8" && h.descr != "|u1")
    throw FormatError(file.string() + ": dtype '" + h.descr +
                      "', expected float32 ('<f4'), float64 ('<f8') or uint8 ('|u1')");
  if (h.shape.size() != 2)
    throw FormatError(file.string() + ": expected a 2-D array, got " + std::to_string(h.shape.size()) + "-D");
  if (expected_cols >= 0 && h.shape[1] != expected_cols)
    throw FormatError(file.string() + ": has " + std::to_string(h.shape[1]) + " columns, expected " +
                      std::to_string(expected_cols));
  if (h.shape[0] > (int64_t{1} << 40) || h.shape[1] > (int64_t{1} << 20))
    throw FormatError(file.string() + ": implausible shape");
  NpyMatrix m{h.shape[0], h.shape[1], {}};
  size_t count = static_cast<size_t>(m.rows * m.cols);
  check_size(file, p, count);
  m.values.resize(count);
  const char* src = p.bytes.data() + h.data_begin;
  if (h.descr == "<f4") {
    std::memcpy(m.values.data(), src, count * 4);
  } else if (h.descr == "|u1") {
    for (size_t i = 0; i < count; ++i) m.values[i] = static_cast<unsigned char>(src[i]);
  } else {
    for (size_t i = 0; i < count; ++i) {
      double v;
      std::memcpy(&v, src + 8 * i, 8);
      m.values[i] = static_cast<float>(v);
    }
  }
  for (size_t i = 0; i < count; ++i)
    if (!std::isfinite(m.values[i]))
      throw FormatError(file.string() + ": row " + std::to_string(i / m.cols) + ", column " + std::to_string(i % m.cols) +
                        " is not finite (" + std::to_string(m.values[i]) + ")");
  return m;
}

std::vector<int64_t> read_npy_int64(const std::filesystem::path& file) {
  Parsed p = parse(file);
  const NpyHeader& h = p.header;
  if (h.descr != "<i8" && h.descr != "<i4" && h.descr != "|u1")
    throw FormatError(file.string() + ": dtype '" + h.descr +
                      "', expected int64 ('<i8'), int32 ('<i4') or uint8 ('|u1')");
  if (h.shape.size() != 1)
    throw FormatError(file.string() + ": expected a 1-D array, got " + std::to_string(h.shape.size()) + "-D");
  if (h.shape[0] > (int64_t{1} << 40)) throw FormatError(file.string() + ": implausible shape");
  size_t count = static_cast<size_t>(h.shape[0]);
  check_size(file, p, count);
  std::vector<int64_t> out(count);
  const char* src = p.bytes.data() + h.data_begin;
  for (size_t i = 0; i < count; ++i) {
    if (h.descr == "<i8") {
      std::memcpy(&out[i], src + 8 * i, 8);
    } else if (h.descr == "|u1") {
      out[i] = static_cast<unsigned char>(src[i]);
    } else {
      int32_t v;
      std::memcpy(&v, src + 4 * i, 4);
      out[i] = v;
    }
  }
  return out;
}

}  // namespace set
