#include "app/policy_flag.h"

#include <algorithm>

#include "engine/policy/learned_walk.h"
#include "estimator/io/format_error.h"

namespace set::app {

cli::Flag policy_flag() {
  return {"policy", "NAME",
          "the controller: model (the model-based FSM with every skill), rl-walk (the learned walking policy, "
          "assets/weights/policy-rl-walk.safetensors; no skills), rl-walk-VARIANT, or a policy file (.safetensors)",
          "model"};
}

namespace {
bool names_a_file(const std::string& name) { return std::filesystem::path(name).extension() == ".safetensors"; }
}  // namespace

std::filesystem::path policy_file(const std::string& name, const std::filesystem::path& root) {
  if (names_a_file(name)) return name;
  return learned_policy_file(root, name);
}

std::vector<std::pair<std::string, PolicyConfig>> shipped_policies(const std::filesystem::path& root,
                                                                   const PolicyConfig& model,
                                                                   std::vector<std::string>& notes) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(root / "assets" / "weights", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("policy-", 0) == 0 && entry.path().extension() == ".safetensors") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<std::pair<std::string, PolicyConfig>> out;
  for (const auto& file : files) {
    PolicyConfig p = model;
    try {
      p.learned_walk = load_learned_walk(file);
    } catch (const FormatError& e) {
      notes.push_back(std::string("policy not loaded: ") + e.what());
      continue;
    }
    out.emplace_back(file.stem().string().substr(7), p);
  }
  return out;
}

std::string apply_policy_flag(const cli::Args& args, const std::filesystem::path& root, PolicyConfig& policy) {
  const std::string name = args.has("policy") ? args.str("policy") : "model";
  if (name == "model") return name;
  const bool file = names_a_file(name);
  if (!file && name != "rl-walk" && name.rfind("rl-walk-", 0) != 0)
    throw cli::UsageError("--policy: unknown policy '" + name +
                          "' (model, rl-walk, rl-walk-VARIANT or a .safetensors file)");
  const std::filesystem::path path = policy_file(name, root);
  if (!std::filesystem::is_regular_file(path))
    throw cli::UsageError("--policy " + name + ": no policy file " + path.string() +
                          (file ? "" : " (train one: set-inspector train --policy rl-walk --out DIR)"));
  try {
    policy.learned_walk = load_learned_walk(path);
  } catch (const FormatError& e) {
    throw cli::UsageError(std::string("--policy ") + name + ": " + e.what());
  }
  return name;
}

}  // namespace set::app
