#pragma once
// --policy NAME, shared by serve, eval, record and collect: the controller that drives the robot.
//   model     the model-based FSM (configs/policy/, configs/skills/), every skill; the default
//   rl-walk   the learned walking policy, assets/weights/policy-rl-walk.safetensors (no skills)
//   rl-walk-<variant>  assets/weights/policy-rl-walk-<variant>.safetensors
//   FILE      a policy file `train --policy rl-walk` wrote (a path ending in .safetensors)
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "app/cli.h"
#include "engine/policy/policy_config.h"

namespace set::app {

cli::Flag policy_flag();
// The policy --policy names loaded into policy.learned_walk (left null for model); returns the
// name. Throws cli::UsageError for an unknown name or a file that does not load.
std::string apply_policy_flag(const cli::Args& args, const std::filesystem::path& root, PolicyConfig& policy);
// Every learned policy shipped in assets/weights (policy-NAME.safetensors, named NAME), each as
// model with its learned_walk set; a file that does not load is left out with a note saying why.
std::vector<std::pair<std::string, PolicyConfig>> shipped_policies(const std::filesystem::path& root,
                                                                   const PolicyConfig& model,
                                                                   std::vector<std::string>& notes);
// The file a learned policy's name stands for (name "rl-walk..." or a .safetensors path).
std::filesystem::path policy_file(const std::string& name, const std::filesystem::path& root);

}  // namespace set::app
