#pragma once
// The worked example of docs/extending.md, "Adding a skill": a hop in one file and one
// registration (hop_skill.cpp). Its config is configs/skills/hop.json under the project root
// (tests/extending/hop.json is the one the tests use).
#include <array>
#include <filesystem>

#include "engine/policy/skill_table.h"

namespace set::example {

struct HopConfig {
  std::array<double, 2> height_range{0.25, 0.35};  // m: the apex targets it accepts
  double crouch_time = 0.15;                        // s: down to the crouch
  double push_time = 0.10;                          // s: straightening the legs hard
  std::array<double, 3> crouch_pose{0.0, 0.95, -1.8};  // abad, hip, knee (rad)
  std::array<double, 3> push_pose{0.0, 0.75, -1.3};
};

HopConfig load_hop_config(const std::filesystem::path& file);

// The skill's place in the table (registered when the program starts).
Skill hop_skill();

}  // namespace set::example
