#pragma once
// SET's parameters: one flat buffer with named views, in the order of the forward pass.
// Tensor names and shapes follow PyTorch (a Linear weight is [out, in]) so that a reference model
// in PyTorch loads the weight file as it is.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "estimator/dataset.h"
#include "estimator/nn/params.h"
#include "estimator/set/set_config.h"

namespace set {

struct SetLayout {
  struct Block {
    size_t ln1_g, ln1_b;      // (d) pre-attention LayerNorm
    size_t qkv_w, qkv_b;      // (3d, d), (3d): query, key, value rows in that order
    size_t proj_w, proj_b;    // (d, d), (d)
    size_t ln2_g, ln2_b;      // (d) pre-MLP LayerNorm
    size_t fc_w, fc_b;        // (4d, d), (4d)
    size_t mproj_w, mproj_b;  // (d, 4d), (d)
  };
  size_t obs_w, obs_b;    // embed_obs (d, obs_dim), (d)
  size_t priv_w = 0, priv_b = 0;  // embed_priv (d, priv_dim), (d); absent without feedback
  size_t step;            // embed_step (H, d): learned, indexed by position in the window
  size_t eln_g, eln_b;    // embed_ln (d)
  std::vector<Block> blocks;
  size_t lnf_g, lnf_b;    // ln_f (d)
  size_t head_w, head_b;  // head (priv_dim, d), (priv_dim)
  ParamList params;
};

SetLayout make_set_layout(const SetConfig& config);

// GPT-2 initialization: Linear and embedding weights ~ N(0, 0.02), the residual projections
// scaled by 1/sqrt(2 blocks), biases 0, LayerNorm gains 1. Deterministic from the seed.
std::vector<float> init_set_params(const SetConfig& config, uint64_t seed);

struct SetModelFile {
  SetConfig config;
  Normalization normalization;
  std::vector<float> params;  // make_set_layout(config).params.total()
};

// The model config and normalization go into __metadata__ ("config", "normalization"), and
// `training` (how it was made: config, split, best step), when given, into "training".
void save_set_model(const std::filesystem::path& file, const SetModelFile& model,
                    const nlohmann::json& training = nullptr);
// Throws FormatError naming the file: bad file, not a SET file, wrong shapes, wrong dims.
SetModelFile load_set_model(const std::filesystem::path& file);

}  // namespace set
