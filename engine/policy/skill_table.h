#pragma once
// The skill table: one entry per skill the policy can run, in the order everything lists them
// (the built-ins jump, backflip, sideflip, then the skills register_skill adds). The policy's
// skill slots, the names requests and flags accept, the dashboard's buttons, the collect tasks and
// the evaluation suites' skills all come from it.
#include <any>
#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/policy/policy_config.h"
#include "engine/policy/skill.h"
#include "engine/policy/skill_state.h"

namespace set {

struct SkillEntry {
  // What requests, flags and the dashboard call the skill: its config is configs/skills/NAME.json,
  // its collect task and its scenario (configs/scenarios/NAME.json) have the same name.
  std::string name;
  std::string label;  // the dashboard's button
  std::string key;    // the dashboard's keyboard key: one lower-case letter
  // Reads the config file into the policy config. A required skill's file must exist; an optional
  // skill is left out of the policy where its file is missing.
  std::function<void(const std::filesystem::path& file, PolicyConfig& config)> load;
  bool required = false;
  // The skill's FSM state, built from the policy config; null where the config lacks the skill.
  std::function<std::unique_ptr<SkillState>(const PolicyConfig& config)> make_state;
  // The apex targets (m) the config's skill accepts; nullopt where the config lacks the skill.
  std::function<std::optional<std::array<double, 2>>(const PolicyConfig& config)> height_range;
  // For a flip (the Flip state playing a plan): the plan's place in the policy config; null for
  // every other skill. A flip turns 360° (the trials check it) and has a failed-flip trial.
  std::optional<FlipConfig> PolicyConfig::*flip = nullptr;

  std::string config_file() const { return "configs/skills/" + name + ".json"; }  // under the root
};

// Every skill, in the table's order.
std::vector<Skill> all_skills();
std::vector<std::string> skill_names();  // the same order
// "jump, backflip or sideflip": the names, for messages.
std::string skill_choices();
// Throws std::out_of_range for Skill::None and for a place the table does not have.
const SkillEntry& skill_entry(Skill skill);
bool is_flip(Skill skill);  // the entry has a flip plan (false for Skill::None)

// Adds a skill after the others and returns it. Call it before anything reads the table on
// another thread (first thing in main, or in a test). Throws std::invalid_argument naming the
// field for an empty or taken name, a key that is not one lower-case letter or is taken, or a
// missing load, make_state or height_range.
Skill register_skill(SkillEntry entry);

// The entry of a skill kept in PolicyConfig::skill_configs under its name: State is built as
// State(policy, config) from the Config load_config reads, Config has a height_range. Optional
// (where configs/skills/NAME.json is missing the policy lacks it).
template <class State, class Config>
SkillEntry skill_entry_of(std::string name, std::string label, std::string key,
                          Config (*load_config)(const std::filesystem::path& file)) {
  auto config_of = [name](const PolicyConfig& policy) -> const Config* {
    auto it = policy.skill_configs.find(name);
    return it == policy.skill_configs.end() ? nullptr : std::any_cast<Config>(&it->second);
  };
  SkillEntry e;
  e.name = name;
  e.label = std::move(label);
  e.key = std::move(key);
  e.load = [name, load_config](const std::filesystem::path& file, PolicyConfig& policy) {
    policy.skill_configs[name] = load_config(file);
  };
  e.make_state = [config_of](const PolicyConfig& policy) -> std::unique_ptr<SkillState> {
    const Config* config = config_of(policy);
    if (!config) return nullptr;
    return std::make_unique<State>(policy, *config);
  };
  e.height_range = [config_of](const PolicyConfig& policy) -> std::optional<std::array<double, 2>> {
    const Config* config = config_of(policy);
    if (!config) return std::nullopt;
    return config->height_range;
  };
  return e;
}

}  // namespace set
