#include "estimator/set/set_config.h"

#include "common/config_reader.h"
#include "estimator/io/format_error.h"

namespace set {

void SetConfig::validate(const std::string& where) const {
  auto fail = [&](const std::string& what) { return FormatError(where + ": SET config: " + what); };
  if (obs_dim < 1 || obs_dim > 4096) throw fail("obs_dim must be in [1, 4096]");
  if (priv_dim < 1 || priv_dim > 4096) throw fail("priv_dim must be in [1, 4096]");
  if (d_model < 1 || d_model > 4096) throw fail("d_model must be in [1, 4096]");
  if (heads < 1 || heads > d_model || d_model % heads != 0)
    throw fail("heads must divide d_model (d_model " + std::to_string(d_model) + ", heads " + std::to_string(heads) + ")");
  if (blocks < 1 || blocks > 64) throw fail("blocks must be in [1, 64]");
  if (context < 1 || context > 1024) throw fail("context must be in [1, 1024]");
  if (!(dropout >= 0 && dropout < 1)) throw fail("dropout must be in [0, 1)");
}

nlohmann::json SetConfig::to_json() const {
  nlohmann::json j = {{"model", "set"}, {"obs_dim", obs_dim}, {"priv_dim", priv_dim}, {"d_model", d_model},
                      {"heads", heads},  {"blocks", blocks},   {"context", context},   {"dropout", dropout}};
  if (!feedback) j["feedback"] = false;  // absent for the default, so files with feedback are unchanged
  return j;
}

SetConfig SetConfig::from_json(const nlohmann::json& j, const std::string& where) {
  SetConfig c;
  try {
    if (!j.is_object() || j.value("model", "") != "set") throw FormatError(where + ": not a SET model config");
    c.obs_dim = j.at("obs_dim").get<int>();
    c.priv_dim = j.at("priv_dim").get<int>();
    c.d_model = j.at("d_model").get<int>();
    c.heads = j.at("heads").get<int>();
    c.blocks = j.at("blocks").get<int>();
    c.context = j.at("context").get<int>();
    c.dropout = j.at("dropout").get<double>();
    if (j.contains("feedback")) c.feedback = j.at("feedback").get<bool>();
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(where + ": SET config: " + e.what());
  }
  c.validate(where);
  return c;
}

SetConfig SetConfig::from_reader(ConfigReader& r) {
  SetConfig c;
  r.read("d_model", c.d_model, 1, 4096);
  r.read("heads", c.heads, 1, 4096);
  r.read("blocks", c.blocks, 1, 64);
  r.read("context", c.context, 1, 1024);
  r.read("dropout", c.dropout, 0.0, 0.95);
  if (r.has("feedback")) r.read("feedback", c.feedback);
  if (c.d_model % c.heads != 0) r.fail("heads", "must divide d_model (" + std::to_string(c.d_model) + ")");
  return c;
}

}  // namespace set
