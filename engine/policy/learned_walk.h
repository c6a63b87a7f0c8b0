#pragma once
// A learned walking policy (PPO, `train --policy rl-walk`) as the FSM runs it in Locomotion's
// place: the actor and the interface it was trained with, read from its policy file.
#include <filesystem>
#include <memory>
#include <string>

#include "engine/policy/walk_policy_io.h"
#include "rl/actor_policy.h"

namespace set {

struct LearnedWalk {
  ActorPolicy actor;
  WalkPolicyIo io;
  int policy_hz = 50;          // the rate it acts at (its training's)
  int trained_physics_hz = 0;  // its training's physics rate (deployment runs at the sim's own)
  std::filesystem::path file;
};

// Reads the policy file and the interface from its run config's "env" section. Throws FormatError
// naming the file for anything ActorPolicy::load refuses, an "env" section without the interface
// keys, an input size other than the interface's, or an action size other than 12 joints.
std::shared_ptr<const LearnedWalk> load_learned_walk(const std::filesystem::path& file);

// Where a shipped learned policy named name ("rl-walk", "rl-walk-blind", ...) lives:
// root/assets/weights/policy-<name>.safetensors, and its training run's folder (checkpoint,
// run.json, curve.csv) root/assets/weights/<name>-run/.
std::filesystem::path learned_policy_file(const std::filesystem::path& root, const std::string& name);
std::filesystem::path learned_policy_run(const std::filesystem::path& root, const std::string& name);

}  // namespace set
