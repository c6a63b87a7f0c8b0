#pragma once
// A skill the policy can be asked for: a place in the skill table (skill_table.h), or none.
#include <optional>
#include <string>

namespace set {

class Skill {
 public:
  constexpr Skill() = default;  // Skill::None
  constexpr explicit Skill(int index) : index_(index) {}
  // None, and the built-in skills at their places in the table.
  static const Skill None, Jump, Backflip, Sideflip;

  constexpr int index() const { return index_; }  // −1 for None
  constexpr bool operator==(const Skill&) const = default;

 private:
  int index_ = -1;
};

inline constexpr Skill Skill::None{};
inline constexpr Skill Skill::Jump{0};
inline constexpr Skill Skill::Backflip{1};
inline constexpr Skill Skill::Sideflip{2};

// The skill's name in the table: jump | backflip | sideflip | a registered skill's ("none" for
// Skill::None and for a place the table does not have).
const char* skill_name(Skill skill);
// The skill of a name skill_name gives; nullopt for any other name ("none" included).
std::optional<Skill> skill_from_name(const std::string& name);

}  // namespace set
