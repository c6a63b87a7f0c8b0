#include "estimator/io/safetensors.h"

#include <algorithm>
#include <cmath>
#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/json_text.h"

namespace set {

static_assert(std::endian::native == std::endian::little, "weight files are little-endian");

namespace {

constexpr uint64_t kMaxHeaderBytes = 100ull << 20;

size_t shape_count(const std::vector<int64_t>& shape) {
  size_t n = 1;
  for (int64_t d : shape) n *= static_cast<size_t>(d);
  return n;
}

std::string read_whole_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FormatError(file.string() + ": cannot open the weight file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

void TensorFile::add(const std::string& name, const std::vector<int64_t>& shape, const float* data) {
  if (has(name)) throw FormatError(source + ": tensor '" + name + "' added twice");
  TensorView v{name, shape, buffer_.size(), shape_count(shape)};
  buffer_.insert(buffer_.end(), data, data + v.count);
  tensors_.push_back(std::move(v));
}

bool TensorFile::has(const std::string& name) const {
  return std::any_of(tensors_.begin(), tensors_.end(), [&](const TensorView& v) { return v.name == name; });
}

const TensorView& TensorFile::find(const std::string& name) const {
  for (const auto& v : tensors_)
    if (v.name == name) return v;
  throw FormatError(source + ": missing tensor '" + name + "'");
}

const float* TensorFile::data(const std::string& name, const std::vector<int64_t>& expected_shape) const {
  const TensorView& v = find(name);
  if (v.shape != expected_shape)
    throw FormatError(source + ": tensor '" + name + "' has shape " + shape_text(v.shape) + ", expected " +
                      shape_text(expected_shape));
  return buffer_.data() + v.offset;
}

const std::string& TensorFile::meta(const std::string& key) const {
  auto it = metadata.find(key);
  if (it == metadata.end()) throw FormatError(source + ": metadata key '" + key + "' is missing");
  return it->second;
}

nlohmann::json TensorFile::meta_json(const std::string& key) const {
  try {
    return parse_json(meta(key));
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(source + ": metadata '" + key + "' is not valid JSON: " + e.what());
  }
}

void write_safetensors(const std::filesystem::path& file, const TensorFile& tensors) {
  nlohmann::json header = nlohmann::json::object();
  size_t offset_bytes = 0;
  for (const auto& v : tensors.tensors()) {
    size_t bytes = v.count * sizeof(float);
    header[v.name] = {{"dtype", "F32"}, {"shape", v.shape}, {"data_offsets", {offset_bytes, offset_bytes + bytes}}};
    offset_bytes += bytes;
  }
  if (!tensors.metadata.empty()) header["__metadata__"] = tensors.metadata;
  std::string text = header.dump();
  while (text.size() % 8 != 0) text.push_back(' ');  // keeps the data 8-byte aligned, as the format allows

  auto tmp = file;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw FormatError(file.string() + ": cannot write the weight file");
    uint64_t n = text.size();
    out.write(reinterpret_cast<const char*>(&n), 8);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    // Tensors are stored in the order added, so the data is the buffer as it is.
    out.write(reinterpret_cast<const char*>(tensors.buffer().data()),
              static_cast<std::streamsize>(tensors.buffer().size() * sizeof(float)));
    if (!out) throw FormatError(file.string() + ": write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw FormatError(file.string() + ": cannot rename the temporary file: " + ec.message());
}

TensorFile read_safetensors(const std::filesystem::path& file) {
  const std::string name = file.string();
  const std::string bytes = read_whole_file(file);
  auto fail = [&](const std::string& what) -> FormatError { return FormatError(name + ": " + what); };
  if (bytes.size() < 8) throw fail("truncated: " + std::to_string(bytes.size()) + " bytes, not even a header length");
  uint64_t header_len = 0;
  std::memcpy(&header_len, bytes.data(), 8);
  if (header_len > kMaxHeaderBytes || header_len > bytes.size() - 8)
    throw fail("bad header: header length " + std::to_string(header_len) + " but the file has " +
               std::to_string(bytes.size()) + " bytes (truncated or not a safetensors file)");
  const size_t data_begin = 8 + header_len;
  const size_t data_size = bytes.size() - data_begin;

  nlohmann::json header;
  try {
    header = parse_json(std::string_view(bytes).substr(8, data_begin - 8));
  } catch (const nlohmann::json::exception& e) {
    throw fail(std::string("bad header: not valid JSON: ") + e.what());
  }
  if (!header.is_object()) throw fail("bad header: the JSON header must be an object");

  struct Entry {
    std::string name;
    std::vector<int64_t> shape;
    size_t begin, end;
  };
  std::vector<Entry> entries;
  TensorFile out;
  out.source = name;
  try {
    for (auto it = header.begin(); it != header.end(); ++it) {
      const std::string& key = it.key();
      const auto& value = it.value();
      if (key == "__metadata__") {
        if (!value.is_object()) throw fail("bad header: __metadata__ must be an object of strings");
        for (auto m = value.begin(); m != value.end(); ++m) {
          if (!m.value().is_string()) throw fail("bad header: __metadata__ value '" + m.key() + "' is not a string");
          out.metadata[m.key()] = m.value().get<std::string>();
        }
        continue;
      }
      if (!value.is_object() || !value.contains("dtype") || !value.contains("shape") ||
          !value.contains("data_offsets"))
        throw fail("bad header: tensor '" + key + "' needs dtype, shape and data_offsets");
      if (!value["dtype"].is_string() || value["dtype"].get<std::string>() != "F32")
        throw fail("tensor '" + key + "' has dtype " + value["dtype"].dump() + "; only F32 is supported");
      const auto& shape = value["shape"];
      const auto& offsets = value["data_offsets"];
      if (!shape.is_array() || !offsets.is_array() || offsets.size() != 2)
        throw fail("bad header: tensor '" + key + "' has a malformed shape or data_offsets");
      Entry e{key, {}, 0, 0};
      size_t count = 1;
      for (const auto& d : shape) {
        if (!d.is_number_unsigned() || d.get<uint64_t>() > data_size)
          throw fail("bad header: tensor '" + key + "' has a bad dimension " + d.dump());
        e.shape.push_back(static_cast<int64_t>(d.get<uint64_t>()));
        count *= static_cast<size_t>(e.shape.back());
        if (count > data_size) throw fail("bad header: tensor '" + key + "' is larger than the file's data");
      }
      for (const auto& o : offsets)
        if (!o.is_number_unsigned()) throw fail("bad header: tensor '" + key + "' has a bad data offset " + o.dump());
      e.begin = offsets[0].get<uint64_t>();
      e.end = offsets[1].get<uint64_t>();
      if (e.begin > e.end || e.end - e.begin != count * sizeof(float))
        throw fail("bad header: tensor '" + key + "' has data_offsets [" + std::to_string(e.begin) + ", " +
                   std::to_string(e.end) + "] that do not match its shape " + shape_text(e.shape));
      if (e.end > data_size)
        throw fail("truncated: tensor '" + key + "' ends at byte " + std::to_string(e.end) + " of the data, but only " +
                   std::to_string(data_size) + " bytes follow the header");
      entries.push_back(std::move(e));
    }
  } catch (const nlohmann::json::exception& e) {
    throw fail(std::string("bad header: ") + e.what());
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.begin < b.begin; });
  // The tensors tile the data section exactly (as the format requires): no gap, no overlap, and
  // no byte after the last one (a file with bytes inserted or appended is refused).
  size_t covered = 0;
  for (const auto& e : entries) {
    if (e.begin != covered)
      throw fail("bad data: tensor '" + e.name + "' starts at byte " + std::to_string(e.begin) + " of the data, not " +
                 std::to_string(covered) + " (a gap or an overlap)");
    covered = e.end;
  }
  if (covered != data_size)
    throw fail("bad data: " + std::to_string(data_size - covered) + " bytes after the last tensor (the header says " +
               std::to_string(covered) + " bytes of data, the file has " + std::to_string(data_size) + ")");
  std::vector<float> tmp;
  for (const auto& e : entries) {
    tmp.resize((e.end - e.begin) / sizeof(float));
    if (!tmp.empty()) std::memcpy(tmp.data(), bytes.data() + data_begin + e.begin, e.end - e.begin);
    for (size_t i = 0; i < tmp.size(); ++i)
      if (!std::isfinite(tmp[i]))
        throw fail("tensor '" + e.name + "' has a non-finite value (" + std::to_string(tmp[i]) + ") at element " +
                   std::to_string(i));
    out.add(e.name, e.shape, tmp.data());
  }
  return out;
}

}  // namespace set
