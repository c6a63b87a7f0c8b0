#pragma once
// The State Estimation Transformer's size, as one struct serialized into the weight file.
#include <string>

#include <nlohmann/json.hpp>

namespace set {

class ConfigReader;

struct SetConfig {
  int obs_dim = 47;     // o
  int priv_dim = 4;     // o' = (h, vx, vy, vz)
  int d_model = 64;     // token width d
  int heads = 4;        // attention heads; d_model % heads == 0
  int blocks = 6;       // GPT decoder blocks (the paper: 6)
  int context = 20;     // H, steps per window (the paper: 20); 2H tokens
  double dropout = 0.1; // embedding, attention and residual dropout, training only
  bool feedback = true; // o' tokens fed back; false: the ablation on o tokens alone (optional key;
                        // written into the file only when false)

  int head_dim() const { return d_model / heads; }
  int tokens_per_step() const { return feedback ? 2 : 1; }
  int tokens() const { return tokens_per_step() * context; }
  // Throws FormatError naming `where` when a value is out of range.
  void validate(const std::string& where) const;
  nlohmann::json to_json() const;
  static SetConfig from_json(const nlohmann::json& j, const std::string& where);
  // Reads the keys d_model, heads, blocks, context, dropout (required) and feedback (optional) from a config.
  static SetConfig from_reader(ConfigReader& reader);
};

}  // namespace set
