#include "app/policy_flag.h"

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
  return root / "assets" / "weights" / ("policy-" + name + ".safetensors");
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
