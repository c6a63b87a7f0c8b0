#include "engine/policy/learned_walk.h"

#include "common/config_reader.h"
#include "estimator/io/format_error.h"

namespace set {

std::shared_ptr<const LearnedWalk> load_learned_walk(const std::filesystem::path& file) {
  auto walk = std::make_shared<LearnedWalk>(LearnedWalk{ActorPolicy::load(file), {}, 50, 0, file});
  const std::string src = file.string();
  const nlohmann::json& run = walk->actor.run_config();
  if (!run.is_object() || !run.contains("env") || !run["env"].is_object())
    throw FormatError(src + ": metadata 'config' has no \"env\" section (the walking interface)");
  try {
    ConfigReader r(run["env"], src + " (metadata config.env)");
    walk->io = read_walk_policy_io(r);
    r.read("policy_hz", walk->policy_hz, 1, 1000);
    r.read("physics_hz", walk->trained_physics_hz, 1, 100000);
  } catch (const ConfigError& e) {
    throw FormatError(e.what());
  }
  if (walk->io.input_dim() != walk->actor.obs_dim())
    throw FormatError(src + ": the actor reads " + std::to_string(walk->actor.obs_dim()) + " values, its " +
                      walk_observations_name(walk->io.observations) + " interface gives " +
                      std::to_string(walk->io.input_dim()));
  if (walk->actor.act_dim() != kNumJoints)
    throw FormatError(src + ": the actor gives " + std::to_string(walk->actor.act_dim()) + " actions, the robot has " +
                      std::to_string(kNumJoints) + " joints");
  return walk;
}

std::filesystem::path learned_policy_file(const std::filesystem::path& root, const std::string& name) {
  return root / "assets" / "weights" / ("policy-" + name + ".safetensors");
}

std::filesystem::path learned_policy_run(const std::filesystem::path& root, const std::string& name) {
  return root / "assets" / "weights" / (name + "-run");
}

}  // namespace set
