#include "estimator/torch/torch_contract.h"

#include <algorithm>

#include "common/config_reader.h"
#include "estimator/observation_names.h"

namespace set {

namespace fs = std::filesystem;

fs::path torch_contract_path(fs::path module) { return module.replace_extension(".contract.json"); }

namespace {

// key_mean and key_std (both or neither), one per column; std > 0.
void read_normalization(ConfigReader& r, const std::string& key, size_t columns, std::vector<float>& mean,
                        std::vector<float>& std) {
  mean.assign(columns, 0.0f);
  std.assign(columns, 1.0f);
  if (!r.has(key + "_mean") && !r.has(key + "_std")) return;
  const auto m = r.number_list(key + "_mean", -1e6, 1e6, columns);
  const auto s = r.number_list(key + "_std", 1e-9, 1e6, columns);
  std::copy(m.begin(), m.end(), mean.begin());
  std::copy(s.begin(), s.end(), std.begin());
}

}  // namespace

TorchContract read_torch_contract(const fs::path& file) {
  ConfigReader r = ConfigReader::from_file(file);
  TorchContract c;
  r.string("format", {kTorchContractFormat});
  const auto& o_names = observation_names();
  const std::vector<std::string> allowed(o_names.begin(), o_names.end());
  for (const auto& name : r.string_list("inputs", allowed)) {
    const int index = observation_index(name);
    if (std::find(c.inputs.begin(), c.inputs.end(), index) != c.inputs.end())
      r.fail("inputs", "\"" + name + "\" is listed twice");
    c.inputs.push_back(index);
  }
  read_normalization(r, "input", c.inputs.size(), c.input_mean, c.input_std);
  c.context = r.integer("context", 1, 1000);
  c.feedback = r.boolean("feedback");
  const auto& p_names = privileged_names();
  const std::vector<std::string> targets(p_names.begin(), p_names.end());
  const auto outputs = r.string_list("outputs", targets);
  if (outputs.size() != kPrivDim)
    r.fail("outputs", "expected each of h, vx, vy, vz once, got " + std::to_string(outputs.size()));
  for (int k = 0; k < kPrivDim; ++k) {
    c.outputs[k] = static_cast<int>(std::find(targets.begin(), targets.end(), outputs[k]) - targets.begin());
    if (std::count(outputs.begin(), outputs.end(), outputs[k]) > 1)
      r.fail("outputs", "\"" + outputs[k] + "\" is listed twice");
  }
  std::vector<float> mean, std;
  read_normalization(r, "output", kPrivDim, mean, std);
  std::copy(mean.begin(), mean.end(), c.output_mean.begin());
  std::copy(std.begin(), std.end(), c.output_std.begin());
  r.read_section("units", c, [](ConfigReader& u, TorchContract&) {
    u.string("h", {"m"});
    for (const char* v : {"vx", "vy", "vz"}) u.string(v, {"m/s"});
  });
  r.string("frame", {"trunk"});
  r.finish();
  return c;
}

}  // namespace set
