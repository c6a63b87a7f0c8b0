#include "engine/live/session/loaded_estimators.h"

#include <algorithm>
#include <stdexcept>

#include "common/text.h"
#include "engine/robot/estimator_factory.h"
#include "engine/scenario/request.h"
#include "estimator/registry/registry.h"

namespace set::session {

LoadedEstimators::LoadedEstimators(Episode& episode, const std::vector<std::string>& names, const Factory& factory) {
  for (const auto& name : names) {
    std::unique_ptr<Estimator> e;
    if (is_builtin_estimator(name)) {
      e = episode.make_builtin_estimator(name);
    } else if (factory) {
      e = factory(name, episode);
    }
    if (!e) {
      missing_.push_back(name);
      continue;
    }
    if (e->attention()) attending_.emplace_back(static_cast<int>(names_.size()), e.get());
    names_.push_back(name);
    episode.add_estimator(timing_.timed(std::move(e)));
  }
  if (names_.empty()) throw std::invalid_argument("a session needs at least one estimator");
}

int LoadedEstimators::index(const std::string& name) const { return index_of_estimator(names_, name); }

const std::string& LoadedEstimators::check(const std::string& name) const {
  if (const int i = index(name); i >= 0) return names_[static_cast<size_t>(i)];
  const std::string loaded = join(names_);
  if (find_estimator_kind(name.substr(0, name.find(':'))))
    throw Unavailable("estimator '" + name + "' is not loaded in this session (loaded: " + loaded + ")");
  throw std::invalid_argument("name: unknown estimator '" + name + "' (loaded: " + loaded + ")");
}

const LoadedEstimators::Attending* LoadedEstimators::watched(int driver) const {
  const Attending* watched = nullptr;
  for (const auto& entry : attending_)
    if (!watched || entry.first == driver) watched = &entry;
  return watched;
}

size_t LoadedEstimators::widest_attention() const {
  size_t floats = 0;
  for (const auto& entry : attending_) floats = std::max(floats, entry.second->attention()->weights.size());
  return floats;
}

}  // namespace set::session
