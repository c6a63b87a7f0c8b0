#pragma once
// The MLP baseline of the paper: the last `history` observations stacked (the paper: 5), through
// `layers` hidden layers (the paper: 3) of `width` units with ReLU, then a linear head to o'.
// Before `history` ticks exist, the oldest observation present fills the missing slots.
#include <string>

#include <nlohmann/json.hpp>

namespace set {

class ConfigReader;

struct MlpConfig {
  int obs_dim = 47;
  int priv_dim = 4;
  int history = 5;      // stacked observations, newest last
  int width = 256;      // hidden units per layer
  int layers = 3;       // hidden layers
  double dropout = 0.0; // after each hidden ReLU, training only

  int input_dim() const { return history * obs_dim; }
  void validate(const std::string& where) const;  // throws FormatError
  nlohmann::json to_json() const;
  static MlpConfig from_json(const nlohmann::json& j, const std::string& where);
  static MlpConfig from_reader(ConfigReader& reader);  // keys history, width, layers, dropout
};

}  // namespace set
