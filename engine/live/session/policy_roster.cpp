#include "engine/live/session/policy_roster.h"

#include <algorithm>
#include <stdexcept>

#include "engine/policy/skill_table.h"

namespace set::session {

PolicyRoster::PolicyRoster(const std::string& name, const PolicyConfig& config) : driving_(name) {
  policies_.emplace_back(name, config);
}

void PolicyRoster::add(const std::string& name, const PolicyConfig& config) {
  for (const auto& p : policies_)
    if (p.first == name) throw std::invalid_argument("policy '" + name + "' added twice");
  policies_.emplace_back(name, config);
}

std::vector<std::string> PolicyRoster::names() const {
  std::vector<std::string> names;
  for (const auto& p : policies_) names.push_back(p.first);
  return names;
}

const PolicyConfig* PolicyRoster::find(const std::string& name) const {
  for (const auto& [n, config] : policies_)
    if (n == name) return &config;
  return nullptr;
}

void PolicyRoster::drive(const std::string& name, std::vector<Skill> skills) {
  {
    std::lock_guard lock(mutex_);
    skills_ = std::move(skills);
    for (size_t i = 0; i < policies_.size(); ++i)
      if (policies_[i].first == name) driving_index_ = i;
  }
  driving_ = name;
}

bool PolicyRoster::skill_available(Skill skill) const {
  std::lock_guard lock(mutex_);
  return std::find(skills_.begin(), skills_.end(), skill) != skills_.end();
}

std::optional<std::array<double, 2>> PolicyRoster::height_range(Skill skill) const {
  std::lock_guard lock(mutex_);
  if (std::find(skills_.begin(), skills_.end(), skill) == skills_.end()) return std::nullopt;
  return skill_entry(skill).height_range(policies_[driving_index_].second);
}

}  // namespace set::session
