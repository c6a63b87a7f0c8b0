#pragma once
// What happened in the live session's current episode, as a scenario (engine/scenario/scenario.h):
// how it started (seed, pose, state, driver) and every request applied, at its time. "Save as
// scenario" writes it; loading that file replays the episode. Written by the sim thread, read by
// any thread.
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/scenario/scenario.h"

namespace set::session {

class EventLog {
 public:
  // A new episode: its start, no events yet.
  void start(uint64_t seed, InitialPose pose, StateId state, bool randomization, const std::string& driver);
  void set_driver(const std::string& driver);  // the driver the episode starts with (a loaded scenario's)
  // A request applied at scenario time t (s). A command applied at the same tick boundary as the
  // previous command replaces it (only the last one acted): the log replays the episode exactly.
  void record(double t, const Request& request);
  // The episode as a scenario with the events before scenario time t (s) only: what a fork replays.
  Scenario before(double t) const;
  // The episode so far as a scenario file, `duration` s long (at least 1 ms, and at least until the
  // last event: what it writes always loads).
  nlohmann::json to_json(double duration) const;

 private:
  mutable std::mutex mutex_;
  Scenario log_;
};

}  // namespace set::session
