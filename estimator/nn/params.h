#pragma once
// Named views into one flat parameter buffer (llama2.c style), shared by SET and the MLP:
// the same list drives weight files, initialization and AdamW's weight-decay groups.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "estimator/io/safetensors.h"

namespace set {

struct ParamTensor {
  std::string name;            // PyTorch-style, e.g. "blocks.0.attn.c_attn.weight"
  std::vector<int64_t> shape;  // PyTorch's: a Linear weight is [out, in]
  size_t offset = 0;           // into the flat buffer
  size_t count = 0;
  bool decay = false;          // AdamW weight decay: Linear weights only (not LayerNorm, bias, embeddings)
};

class ParamList {
 public:
  // Appends a tensor; returns its offset.
  size_t add(const std::string& name, const std::vector<int64_t>& shape, bool decay);
  const std::vector<ParamTensor>& tensors() const { return tensors_; }
  size_t total() const { return total_; }

 private:
  std::vector<ParamTensor> tensors_;
  size_t total_ = 0;
};

// Copies every tensor of the list out of params into a TensorFile (metadata left to the caller).
TensorFile params_to_file(const ParamList& list, const float* params);
// Fills params from the file, checking every tensor's presence and shape, and that the file holds
// no tensor the model does not know (a weight file of another model is an error, not ignored).
void params_from_file(const ParamList& list, const TensorFile& file, float* params);
// Writes a model's weight file: its tensors plus the metadata every estimator file carries
// (format, model config, normalization, and the training record when there is one).
void write_model_file(const std::filesystem::path& file, const ParamList& list, const float* params,
                      const nlohmann::json& config, const nlohmann::json& normalization,
                      const nlohmann::json& training);
// Reads a model's weight file (as write_model_file writes it) into a Model of config,
// normalization and params: the config from its metadata, the normalization for the config's
// dimensions, the parameters of make_layout(config).params. Throws FormatError naming the file.
template <typename Model, typename MakeLayout>
Model read_model_file(const std::filesystem::path& file, MakeLayout make_layout) {
  const TensorFile f = read_safetensors(file);
  Model m;
  m.config = decltype(m.config)::from_json(f.meta_json("config"), f.source);
  m.normalization =
      decltype(m.normalization)::from_json(f.meta_json("normalization"), m.config.obs_dim, m.config.priv_dim, f.source);
  const auto layout = make_layout(m.config);
  m.params.resize(layout.params.total());
  params_from_file(layout.params, f, m.params.data());
  return m;
}

}  // namespace set
