#pragma once
// safetensors weight files (https://github.com/huggingface/safetensors), F32 only:
//   [u64 little-endian header length N][N bytes of JSON header][raw little-endian float32 data]
// The header maps each tensor name to {"dtype": "F32", "shape": [...], "data_offsets": [begin, end]}
// (byte offsets into the data) and "__metadata__" to a string -> string map, where we keep the
// model config and the input/target normalization as JSON text. Python's safetensors and PyTorch
// load these files as they are.
//
// In memory the weights are one flat float buffer with named views into it (llama2.c style).
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimator/io/format_error.h"

namespace set {

struct TensorView {
  std::string name;
  std::vector<int64_t> shape;
  size_t offset = 0;  // in floats, into TensorFile::buffer
  size_t count = 0;   // product of shape
};

class TensorFile {
 public:
  // Appends a tensor (copies count(shape) floats from data).
  void add(const std::string& name, const std::vector<int64_t>& shape, const float* data);
  bool has(const std::string& name) const;
  // Throws FormatError "<source>: missing tensor 'name'".
  const TensorView& find(const std::string& name) const;
  // The tensor's data, checked against the expected shape; throws FormatError on a mismatch.
  const float* data(const std::string& name, const std::vector<int64_t>& expected_shape) const;
  // The metadata value; throws FormatError "<source>: metadata key 'key' is missing".
  const std::string& meta(const std::string& key) const;
  // The metadata value parsed as JSON; also throws FormatError "<source>: metadata 'key' is not
  // valid JSON: ..." when it is not.
  nlohmann::json meta_json(const std::string& key) const;

  const std::vector<TensorView>& tensors() const { return tensors_; }
  const std::vector<float>& buffer() const { return buffer_; }

  std::map<std::string, std::string> metadata;
  std::string source = "<memory>";  // file name, for error messages

 private:
  std::vector<TensorView> tensors_;
  std::vector<float> buffer_;
};

std::string shape_text(const std::vector<int64_t>& shape);  // "[64, 47]"

// Writes atomically (a temporary file renamed over the target). Throws FormatError on I/O failure.
void write_safetensors(const std::filesystem::path& file, const TensorFile& tensors);
// Throws FormatError naming the file for: a missing or truncated file, a bad header (not JSON,
// wrong types, offsets outside the data), a dtype other than F32.
TensorFile read_safetensors(const std::filesystem::path& file);

}  // namespace set
