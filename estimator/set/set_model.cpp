#include "estimator/set/set_model.h"

#include <cmath>

#include "common/random.h"

namespace set {

SetLayout make_set_layout(const SetConfig& c) {
  SetLayout L;
  ParamList& p = L.params;
  const int64_t d = c.d_model;
  L.obs_w = p.add("embed_obs.weight", {d, c.obs_dim}, true);
  L.obs_b = p.add("embed_obs.bias", {d}, false);
  if (c.feedback) {  // without fed-back o' there is no o' embedding
    L.priv_w = p.add("embed_priv.weight", {d, c.priv_dim}, true);
    L.priv_b = p.add("embed_priv.bias", {d}, false);
  }
  L.step = p.add("embed_step.weight", {c.context, d}, false);
  L.eln_g = p.add("embed_ln.weight", {d}, false);
  L.eln_b = p.add("embed_ln.bias", {d}, false);
  for (int l = 0; l < c.blocks; ++l) {
    const std::string b = "blocks." + std::to_string(l) + ".";
    SetLayout::Block k;
    k.ln1_g = p.add(b + "ln_1.weight", {d}, false);
    k.ln1_b = p.add(b + "ln_1.bias", {d}, false);
    k.qkv_w = p.add(b + "attn.c_attn.weight", {3 * d, d}, true);
    k.qkv_b = p.add(b + "attn.c_attn.bias", {3 * d}, false);
    k.proj_w = p.add(b + "attn.c_proj.weight", {d, d}, true);
    k.proj_b = p.add(b + "attn.c_proj.bias", {d}, false);
    k.ln2_g = p.add(b + "ln_2.weight", {d}, false);
    k.ln2_b = p.add(b + "ln_2.bias", {d}, false);
    k.fc_w = p.add(b + "mlp.c_fc.weight", {4 * d, d}, true);
    k.fc_b = p.add(b + "mlp.c_fc.bias", {4 * d}, false);
    k.mproj_w = p.add(b + "mlp.c_proj.weight", {d, 4 * d}, true);
    k.mproj_b = p.add(b + "mlp.c_proj.bias", {d}, false);
    L.blocks.push_back(k);
  }
  L.lnf_g = p.add("ln_f.weight", {d}, false);
  L.lnf_b = p.add("ln_f.bias", {d}, false);
  L.head_w = p.add("head.weight", {c.priv_dim, d}, true);
  L.head_b = p.add("head.bias", {c.priv_dim}, false);
  return L;
}

std::vector<float> init_set_params(const SetConfig& c, uint64_t seed) {
  SetLayout L = make_set_layout(c);
  std::vector<float> w(L.params.total(), 0.f);
  Rng rng(derive_seed("set-init", seed, 0));
  const double resid_scale = 1.0 / std::sqrt(2.0 * c.blocks);
  for (const auto& t : L.params.tensors()) {
    const bool is_gain = t.name.find("ln") != std::string::npos && t.name.ends_with(".weight");
    const bool is_bias = t.name.ends_with(".bias");
    const bool is_resid = t.name.ends_with("c_proj.weight");
    for (size_t i = 0; i < t.count; ++i) {
      float& x = w[t.offset + i];
      if (is_gain) x = 1.f;
      else if (is_bias) x = 0.f;
      else x = static_cast<float>(0.02 * rng.normal() * (is_resid ? resid_scale : 1.0));
    }
  }
  return w;
}

void save_set_model(const std::filesystem::path& file, const SetModelFile& m, const nlohmann::json& training) {
  SetLayout L = make_set_layout(m.config);
  if (m.params.size() != L.params.total())
    throw FormatError(file.string() + ": parameter count " + std::to_string(m.params.size()) +
                      " does not match the config (" + std::to_string(L.params.total()) + ")");
  write_model_file(file, L.params, m.params.data(), m.config.to_json(), m.normalization.to_json(), training);
}

SetModelFile load_set_model(const std::filesystem::path& file) {
  return read_model_file<SetModelFile>(file, make_set_layout);
}

}  // namespace set
