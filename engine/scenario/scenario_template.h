#pragma once
// Scenario templates (docs/scenarios.md, "Templates"): any value of a scenario may be a number or a range
// drawn per trial from a seed, so one file serves a fixed video and an N-trial evaluation:
//   {"uniform": [lo, hi]}     a number drawn uniformly in [lo, hi]
//   {"choice": [a, b, ...]}   one of the listed values (numbers, strings, arrays), equally likely
// "format", "seed" and an event's "type" are never drawn. Values are drawn in file order (object
// keys in sorted order), so a template and a seed give one scenario on every machine.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace set {

struct ScenarioTemplateError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// True when some value of the scenario is a {"uniform"} or {"choice"} range.
bool has_drawn_values(const nlohmann::json& scenario);

// The scenario with every range replaced by a value drawn from seed. Throws
// ScenarioTemplateError "events[2].dv: uniform: ... (in a push event)" naming the event and field.
nlohmann::json draw_scenario_values(const nlohmann::json& scenario, uint64_t seed);

// " (in a push event)": what errors about events[index] add after "events[index].field: ...".
std::string event_kind(const nlohmann::json& events, size_t index);

}  // namespace set
