#include "engine/policy/skill_table.h"

#include "common/text.h"

#include <deque>
#include <stdexcept>

#include "engine/policy/flip.h"
#include "engine/policy/running_jump.h"

namespace set {

namespace {

SkillEntry running_jump_entry() {
  SkillEntry e;
  e.name = "jump";
  e.label = "Jump";
  e.key = "j";
  e.required = true;
  e.load = [](const std::filesystem::path& file, PolicyConfig& policy) { policy.jump = load_jump_config(file); };
  e.make_state = [](const PolicyConfig& policy) -> std::unique_ptr<SkillState> {
    return std::make_unique<RunningJump>(policy, policy.jump);
  };
  e.height_range = [](const PolicyConfig& policy) -> std::optional<std::array<double, 2>> {
    return policy.jump.height_range;
  };
  return e;
}

// A running flip whose plan sits in the policy config's `plan`.
SkillEntry flip_entry(std::string name, std::string label, std::string key,
                      std::optional<FlipConfig> PolicyConfig::*plan) {
  SkillEntry e;
  e.name = std::move(name);
  e.label = std::move(label);
  e.key = std::move(key);
  e.flip = plan;
  e.load = [plan](const std::filesystem::path& file, PolicyConfig& policy) { policy.*plan = load_flip_config(file); };
  e.make_state = [plan](const PolicyConfig& policy) -> std::unique_ptr<SkillState> {
    if (!(policy.*plan)) return nullptr;
    return std::make_unique<Flip>(policy, *(policy.*plan));
  };
  e.height_range = [plan](const PolicyConfig& policy) -> std::optional<std::array<double, 2>> {
    if (!(policy.*plan)) return std::nullopt;
    return (policy.*plan)->height_range;
  };
  return e;
}

// The built-in skills, at the places Skill::Jump, Skill::Backflip and Skill::Sideflip name. A
// deque: register_skill appends without moving the entries (skill_name hands out their names).
std::deque<SkillEntry>& table() {
  static std::deque<SkillEntry> entries = {
      running_jump_entry(),
      flip_entry("backflip", "Backflip", "b", &PolicyConfig::backflip),
      flip_entry("sideflip", "Sideflip", "l", &PolicyConfig::sideflip),
  };
  return entries;
}

}  // namespace

std::vector<Skill> all_skills() {
  std::vector<Skill> skills;
  for (int i = 0; i < static_cast<int>(table().size()); ++i) skills.emplace_back(i);
  return skills;
}

std::vector<std::string> skill_names() { return names_of(table()); }

std::string skill_choices() {
  return join_list(skill_names(), "or");
}

const SkillEntry& skill_entry(Skill skill) {
  if (skill.index() < 0 || skill.index() >= static_cast<int>(table().size()))
    throw std::out_of_range("no skill at place " + std::to_string(skill.index()) + " of the skill table");
  return table()[skill.index()];
}

bool is_flip(Skill skill) { return skill != Skill::None && skill_entry(skill).flip != nullptr; }

const char* skill_name(Skill skill) {
  if (skill.index() < 0 || skill.index() >= static_cast<int>(table().size())) return "none";
  return table()[skill.index()].name.c_str();
}

std::optional<Skill> skill_from_name(const std::string& name) {
  for (Skill s : all_skills())
    if (name == skill_name(s)) return s;
  return std::nullopt;
}

Skill register_skill(SkillEntry entry) {
  auto refuse = [&entry](const std::string& field, const std::string& why) {
    throw std::invalid_argument("register_skill '" + entry.name + "': " + field + ": " + why);
  };
  if (entry.name.empty() || entry.name == "none") refuse("name", "must be a name other than '' and 'none'");
  if (entry.key.size() != 1 || entry.key[0] < 'a' || entry.key[0] > 'z') refuse("key", "must be one lower-case letter");
  for (const auto& e : table()) {
    if (e.name == entry.name) refuse("name", "taken");
    if (e.key == entry.key) refuse("key", "'" + entry.key + "' is " + e.name + "'s");
  }
  if (!entry.load) refuse("load", "missing");
  if (!entry.make_state) refuse("make_state", "missing");
  if (!entry.height_range) refuse("height_range", "missing");
  table().push_back(std::move(entry));
  return Skill(static_cast<int>(table().size()) - 1);
}

}  // namespace set
