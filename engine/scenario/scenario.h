#pragma once
// A scenario (docs/scenarios.md): a seed, a length of sim time, how the
// episode starts and what the user asks of it when, as typed requests. It is read and checked
// once, here; `record`, `eval --scenario`, the paper suite and the live session play it through
// engine/scenario/player.h and engine/scenario/apply.h, and the live session writes what happened
// back as one (to_json).
//
//   {"format": "set-inspector scenario 1", "name", "description",
//    "seed": 7, "duration": 12.0, "randomization": true,
//    "initial": {"pose": "stand|side|back", "state": "stand_up|locomotion|..."},
//    "estimator": "set",                       // the driver when the command line names none
//    "events": [{"t": 1.0, "type": "command", "vx": 1.0}, {"t": 3, "type": "jump", "skill": "jump"},
//               {"t": 5, "type": "push", "dv": 1.5, "direction": "left"}, {"t": 8, "type": "estimator", "name": "kf"},
//               {"after_landing": 1.5, "type": "jump", "skill": "backflip"}]}
//
// A template (values given as {"uniform": [lo, hi]} or {"choice": [...]},
// engine/scenario/scenario_template.h) is drawn from its own seed when read as one scenario.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/policy/fsm_state.h"
#include "engine/robot/sim.h"
#include "engine/scenario/request.h"

namespace set {

// A bad scenario: the message names the file, the key (events[3].dv) and the allowed values.
// A std::invalid_argument, so the HTTP API answers it with 400 like every bad request.
struct ScenarioError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// The longest after_landing delay a scenario may give (s).
inline constexpr double kMaxAfterLanding = 600;

struct TimedRequest {
  double t = 0;  // s from the scenario's start (an event timed after_landing: 0, unused)
  Request request;
  // s after the landing of the latest skill request before it in the file: the robot back in
  // Locomotion after that skill (after a fall, once the reset policy has it walking again; a
  // refused request counts from the refusal). nullopt: the event comes at t.
  std::optional<double> after_landing;
};

struct Scenario {
  std::string source = "scenario";  // the file (or "scenario") that messages name
  std::string format = "set-inspector scenario 1";
  std::string name, description;
  uint64_t seed = 0;
  double duration = 0;                // s of sim time, from the episode's reset
  std::optional<bool> randomization;  // nullopt: configs/randomization.json decides
  InitialPose pose = InitialPose::Stand;
  StateId start = StateId::StandUp;
  std::string estimator;             // the scenario's driver, "" if it names none
  std::vector<TimedRequest> events;  // in file order (the events timed by t among themselves in time order)

  // Names in "estimator" events, in order of first use.
  std::vector<std::string> event_estimators() const;
  // The skill requests' times (-1 for one timed after_landing: known only when it is played) and
  // skills, in order.
  std::vector<std::pair<double, Skill>> skill_requests() const;
};

// Checks every key and value (command ranges from `range`, push limits, skill names, time
// order) and draws a template's values from the scenario's own seed. Throws ScenarioError
// "SOURCE: events[3].dv: ... (in a push event)" (without "SOURCE: " when source is empty, as the
// HTTP API answers: the message then starts with the field).
Scenario parse_scenario(const nlohmann::json& json, const CommandRange& range, const std::string& source = "scenario");
Scenario read_scenario(const std::filesystem::path& file, const CommandRange& range);
// The file's JSON as it is (a template stays a template). Throws ScenarioError.
nlohmann::json read_scenario_json(const std::filesystem::path& file);
// The scenario as a file: what parse_scenario reads back to the same scenario.
nlohmann::json to_json(const Scenario& scenario);

// Throws ScenarioError "SOURCE: events[2].skill: 'sideflip' is not available yet in the policy"
// for the first skill request the policy cannot serve.
void check_skills(const Scenario& scenario, const std::function<bool(Skill)>& available);

// A scenario given on the command line: a path as given when it exists, else a shipped name
// (root/configs/scenarios/NAME or NAME.json); as given when neither exists (the error names it).
std::filesystem::path resolve_scenario(const std::filesystem::path& scenario, const std::filesystem::path& root);

}  // namespace set
