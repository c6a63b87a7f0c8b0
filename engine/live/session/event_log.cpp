#include "engine/live/session/event_log.h"

#include <algorithm>
#include <cmath>

namespace set::session {

void EventLog::start(uint64_t seed, InitialPose pose, StateId state, bool randomization, const std::string& driver) {
  std::lock_guard lock(mutex_);
  log_ = Scenario{};
  log_.seed = seed;
  log_.pose = pose;
  log_.start = state;
  log_.randomization = randomization;
  log_.estimator = driver;
}

void EventLog::set_driver(const std::string& driver) {
  std::lock_guard lock(mutex_);
  log_.estimator = driver;
}

void EventLog::record(double t, const Request& request) {
  t = std::round(t * 1e4) / 1e4;
  std::lock_guard lock(mutex_);
  if (!log_.events.empty()) {
    auto& last = log_.events.back();
    if (std::holds_alternative<CommandRequest>(request) && std::holds_alternative<CommandRequest>(last.request) &&
        t == last.t) {
      last.request = request;
      return;
    }
  }
  log_.events.push_back({t, request});
}

Scenario EventLog::before(double t) const {
  std::lock_guard lock(mutex_);
  Scenario scenario = log_;
  std::erase_if(scenario.events, [&](const TimedRequest& e) { return e.t >= t - 1e-6; });
  scenario.duration = std::max(t, 1e-3);
  return scenario;
}

nlohmann::json EventLog::to_json(double duration) const {
  std::lock_guard lock(mutex_);
  Scenario scenario = log_;
  // A file that loads and replays every event: at least 1 ms (a scenario lasts a positive time,
  // also when saved right after a reset) and at least until the last event.
  scenario.duration = std::max(std::round(duration * 1e3) / 1e3, 1e-3);
  if (!scenario.events.empty()) scenario.duration = std::max(scenario.duration, scenario.events.back().t);
  return set::to_json(scenario);
}

}  // namespace set::session
