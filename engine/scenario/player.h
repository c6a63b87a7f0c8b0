#pragma once
// A scenario played against one Episode headless, in sim time: its requests apply at the first
// tick boundary at or after their times, in file order, through engine/scenario/apply.h. An event
// timed after_landing is due that long after the robot is back in Locomotion from the latest skill
// request before it (a refused request: after the refusal); one timed by t is due at t, but not
// before the events before it.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/robot/episode.h"
#include "engine/scenario/apply.h"
#include "engine/scenario/scenario.h"

namespace set {

struct PlayOptions {
  // Check the scenario against the episode when the player is made (see ScenarioPlayer). False
  // for a caller that checked each request itself when it was given, with its own errors (the
  // live session): a request the episode cannot take is then refused when it is due.
  bool check = true;
  // Called after each request the player applies, with what became of it.
  std::function<void(const Request&, const Applied&)> on_applied;
};

class ScenarioPlayer {
 public:
  // Keeps a copy of the scenario. names: the episode's estimators in order, as given (e.g.
  // "set"). Throws ScenarioError naming the source when an "estimator" event names one that is
  // not loaded, or a skill request asks for a skill the policy lacks (unless options.check is false).
  ScenarioPlayer(Episode& episode, const Scenario& scenario, std::vector<std::string> names, PlayOptions options = {});

  // Resets the episode to the scenario's seed (or seed_override), pose and start state.
  void reset(std::optional<uint64_t> seed_override = std::nullopt);
  double scenario_time() const;                      // s since reset
  double start_time() const { return start_time_; }  // sim time at reset
  // Applies every request due at the current scenario time; call before each tick (it also
  // watches for the landing that after_landing events count from).
  void apply_due();
  // Applies due requests, then ticks until scenario time reaches t (tick boundaries: the first
  // tick at or after t). Returns the telemetry rows made on the way (estimator ticks).
  std::vector<TelemetryRow> advance_to(double t);

  // The latest request as text ("push 1.5 m/s left", "jump refused: ...") and its scenario time.
  const std::string& last_event() const { return last_event_; }
  double last_event_time() const { return last_event_time_; }
  // Requests clamped or refused, with their times ("t 3.00 s: jump: a skill is already running").
  const std::vector<std::string>& refusals() const { return refusals_; }

 private:
  Episode& episode_;
  Scenario scenario_;
  std::vector<std::string> names_;
  PlayOptions options_;
  size_t next_ = 0;
  double start_time_ = 0;
  // The latest skill request: waiting for it to land, and the scenario time it landed (or was
  // refused) at; -1 before any.
  bool awaiting_landing_ = false;
  double landed_at_ = -1;
  std::string last_event_;
  double last_event_time_ = -1;
  std::vector<std::string> refusals_;
};

}  // namespace set
