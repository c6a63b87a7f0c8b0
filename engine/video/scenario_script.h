#pragma once
// A scenario file (DESIGN.md "Scenario"; the format the web session saves and loads) played
// against an Episode headless, in sim time: the events are checked by the session's own parser
// (engine/session/requests.h) and applied at tick boundaries exactly as the live session does.
//
//   {"format": "set-inspector scenario 1", "name", "description",
//    "seed": 7, "duration": 12.0, "randomization": true,
//    "initial": {"pose": "stand|side|back", "state": "stand_up|locomotion|..."},
//    "estimator": "set",                       // the driver when the command line names none
//    "events": [{"t": 1.0, "type": "command", "vx": 1.0}, {"t": 3, "type": "jump", "skill": "jump"},
//               {"t": 5, "type": "push", "dv": 1.5, "direction": "left"}, {"t": 8, "type": "estimator", "name": "kf"}]}
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/episode.h"
#include "engine/session/requests.h"

namespace set::video {

struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ScenarioScript {
  std::string source;  // the file (or "scenario") that messages name
  nlohmann::json json;
  uint64_t seed = 0;
  double duration = 0;                 // s of sim time, from the episode's reset
  std::optional<bool> randomization;   // nullopt: configs/randomization.json decides
  InitialPose pose = InitialPose::Stand;
  StateId start = StateId::StandUp;
  std::string estimator;                      // the scenario's driver, "" if it names none
  std::vector<std::string> event_estimators;  // names in "estimator" events, first use order
};

// Reads the JSON and checks what the session's parser leaves to the player (duration,
// randomization, initial, each event's type and time order); event values are checked when the
// player is made (check_scenario_events). A template's ranges ({"uniform"}, {"choice"}:
// engine/evaluation/scenario_template.h) are drawn from the scenario's own seed. Throws
// ScenarioError naming the file and the key.
ScenarioScript read_scenario(const std::filesystem::path& file);
ScenarioScript scenario_from_json(const nlohmann::json& json, const std::string& source = "scenario");

// Checks each event's values as the session's parser does (command ranges, push limits, skill
// names) and, when skill_available is given, that the policy has the skill. Throws ScenarioError
// "FILE: events[3].dv: ... (in a push event)" naming the file, the event and the field.
void check_scenario_events(const ScenarioScript& script, const CommandRange& range,
                           const std::function<bool(Skill)>& skill_available = {});

// Plays a script's events on one episode.
class ScenarioPlayer {
 public:
  // Keeps a copy of the script. names: the episode's estimators in order, as given (e.g. "set") — "set" also finds "set:all".
  // Throws ScenarioError when an event is bad (the parser's message, prefixed with the source).
  ScenarioPlayer(Episode& episode, const ScenarioScript& script, std::vector<std::string> names);

  // Resets the episode to the script's seed (or seed_override), pose and start state.
  void reset(std::optional<uint64_t> seed_override = std::nullopt);
  double scenario_time() const;  // s since reset
  double start_time() const { return start_time_; }  // sim time at reset
  // Applies every event due at the current scenario time; call before each tick.
  void apply_due();
  // Applies due events, then ticks until scenario time reaches t (tick boundaries: the first
  // tick at or after t). Returns the telemetry rows made on the way (estimator ticks).
  std::vector<TelemetryRow> advance_to(double t);

  // The latest event as text ("push 1.5 m/s left", "jump refused: ...") and its scenario time.
  const std::string& last_event() const { return last_event_; }
  double last_event_time() const { return last_event_time_; }
  // Requests the policy refused, with their times ("t 3.00 s: jump: a skill is already running").
  const std::vector<std::string>& refusals() const { return refusals_; }
  const std::vector<std::string>& estimator_names() const { return names_; }

 private:
  int index_of(const std::string& name) const;
  void apply(const session::Request& request);

  Episode& episode_;
  ScenarioScript script_;
  std::vector<std::string> names_;
  std::vector<nlohmann::json> events_;  // checked, sorted by t
  size_t next_ = 0;
  double start_time_ = 0;
  std::string last_event_;
  double last_event_time_ = -1;
  std::vector<std::string> refusals_;
};

}  // namespace set::video
