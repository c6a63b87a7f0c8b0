#include "estimator/nn/params.h"

#include <algorithm>

namespace set {

size_t ParamList::add(const std::string& name, const std::vector<int64_t>& shape, bool decay) {
  size_t count = 1;
  for (int64_t d : shape) count *= static_cast<size_t>(d);
  tensors_.push_back({name, shape, total_, count, decay});
  total_ += count;
  return tensors_.back().offset;
}

TensorFile params_to_file(const ParamList& list, const float* params) {
  TensorFile f;
  for (const auto& t : list.tensors()) f.add(t.name, t.shape, params + t.offset);
  return f;
}

void params_from_file(const ParamList& list, const TensorFile& file, float* params) {
  for (const auto& t : list.tensors()) {
    const float* src = file.data(t.name, t.shape);
    std::copy(src, src + t.count, params + t.offset);
  }
  for (const auto& v : file.tensors()) {
    bool known = std::any_of(list.tensors().begin(), list.tensors().end(),
                             [&](const ParamTensor& t) { return t.name == v.name; });
    if (!known) throw FormatError(file.source + ": unexpected tensor '" + v.name + "' (a weight file of another model?)");
  }
}

void write_model_file(const std::filesystem::path& file, const ParamList& list, const float* params,
                      const nlohmann::json& config, const nlohmann::json& normalization,
                      const nlohmann::json& training) {
  TensorFile f = params_to_file(list, params);
  f.metadata["format"] = "set-inspector";
  f.metadata["config"] = config.dump();
  f.metadata["normalization"] = normalization.dump();
  if (!training.is_null()) f.metadata["training"] = training.dump();
  write_safetensors(file, f);
}

}  // namespace set
