#pragma once
// The policies a live session can drive with, by name (the constructor's first, then those added
// before the sim starts), and the one driving: its name (the sim thread's) and its skills (read
// by any thread, to check a request before it is queued).
#include <array>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/policy/policy.h"

namespace set::session {

class PolicyRoster {
 public:
  // The first policy, driving (its skills: drive()).
  PolicyRoster(const std::string& name, const PolicyConfig& config);

  // Throws std::invalid_argument for a name given twice.
  void add(const std::string& name, const PolicyConfig& config);
  std::vector<std::string> names() const;                   // in the order added
  const PolicyConfig* find(const std::string& name) const;  // null: no such policy
  // The range commands are clamped to: the first policy's.
  const CommandRange& command_range() const { return policies_.front().second.command_range; }

  // The driving policy is now `name`, with these skills.
  void drive(const std::string& name, std::vector<Skill> skills);
  const std::string& driving() const { return driving_; }  // sim thread
  bool skill_available(Skill skill) const;
  // The apex targets (m) the driving policy's skill accepts; nullopt where it lacks the skill.
  std::optional<std::array<double, 2>> height_range(Skill skill) const;

 private:
  std::vector<std::pair<std::string, PolicyConfig>> policies_;  // fixed once the sim runs
  std::string driving_;
  mutable std::mutex mutex_;  // over skills_ and driving_index_
  std::vector<Skill> skills_;
  size_t driving_index_ = 0;  // the driving policy's place in policies_
};

}  // namespace set::session
