#include "estimator/mlp/mlp_config.h"

#include "common/config_reader.h"
#include "estimator/io/format_error.h"

namespace set {

void MlpConfig::validate(const std::string& where) const {
  auto fail = [&](const std::string& what) { return FormatError(where + ": MLP config: " + what); };
  if (obs_dim < 1 || obs_dim > 4096 || priv_dim < 1 || priv_dim > 4096) throw fail("obs_dim, priv_dim in [1, 4096]");
  if (history < 1 || history > 256) throw fail("history must be in [1, 256]");
  if (width < 1 || width > 8192) throw fail("width must be in [1, 8192]");
  if (layers < 1 || layers > 16) throw fail("layers must be in [1, 16]");
  if (!(dropout >= 0 && dropout < 1)) throw fail("dropout must be in [0, 1)");
}

nlohmann::json MlpConfig::to_json() const {
  return {{"model", "mlp"}, {"obs_dim", obs_dim}, {"priv_dim", priv_dim}, {"history", history},
          {"width", width}, {"layers", layers},   {"dropout", dropout}};
}

MlpConfig MlpConfig::from_json(const nlohmann::json& j, const std::string& where) {
  MlpConfig c;
  try {
    if (!j.is_object() || j.value("model", "") != "mlp") throw FormatError(where + ": not an MLP model config");
    c.obs_dim = j.at("obs_dim").get<int>();
    c.priv_dim = j.at("priv_dim").get<int>();
    c.history = j.at("history").get<int>();
    c.width = j.at("width").get<int>();
    c.layers = j.at("layers").get<int>();
    c.dropout = j.at("dropout").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(where + ": MLP config: " + e.what());
  }
  c.validate(where);
  return c;
}

MlpConfig MlpConfig::from_reader(ConfigReader& r) {
  MlpConfig c;
  r.read("history", c.history, 1, 256);
  r.read("width", c.width, 1, 8192);
  r.read("layers", c.layers, 1, 16);
  r.read("dropout", c.dropout, 0.0, 0.95);
  return c;
}

}  // namespace set
