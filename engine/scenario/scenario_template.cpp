#include "engine/scenario/scenario_template.h"

#include <cmath>

#include "common/random.h"

namespace set {

namespace {

using nlohmann::json;

bool is_range(const json& v) {
  return v.is_object() && v.size() == 1 && (v.contains("uniform") || v.contains("choice"));
}

bool any_range(const json& v) {
  if (is_range(v)) return true;
  if (v.is_object() || v.is_array())
    for (const auto& x : v)
      if (any_range(x)) return true;
  return false;
}

json draw_range(const json& v, Rng& rng, const std::string& where) {
  if (v.contains("uniform")) {
    const auto& r = v["uniform"];
    if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number())
      throw ScenarioTemplateError(where + "uniform: must be [lo, hi] (two numbers)");
    double lo = r[0].get<double>(), hi = r[1].get<double>();
    if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi)
      throw ScenarioTemplateError(where + "uniform: [" + r[0].dump() + ", " + r[1].dump() + "] needs lo <= hi");
    return rng.uniform(lo, hi);
  }
  const auto& c = v["choice"];
  if (!c.is_array() || c.empty()) throw ScenarioTemplateError(where + "choice: must be a non-empty array of values");
  for (const auto& option : c)
    if (any_range(option)) throw ScenarioTemplateError(where + "choice: options cannot be ranges themselves");
  size_t k = std::min(c.size() - 1, static_cast<size_t>(rng.uniform() * static_cast<double>(c.size())));
  return c[k];
}

json draw(const json& v, Rng& rng, const std::string& where) {
  if (is_range(v)) return draw_range(v, rng, where);
  if (v.is_array()) {
    json out = json::array();
    for (size_t i = 0; i < v.size(); ++i) out.push_back(draw(v[i], rng, where + "[" + std::to_string(i) + "] "));
    return out;
  }
  if (v.is_object()) {
    json out = json::object();
    for (auto it = v.begin(); it != v.end(); ++it) out[it.key()] = draw(it.value(), rng, where + it.key() + ": ");
    return out;
  }
  return v;
}

}  // namespace

std::string event_kind(const json& events, size_t index) {
  if (events.is_array() && index < events.size() && events[index].is_object() && events[index].contains("type") &&
      events[index]["type"].is_string())
    return " (in a " + events[index]["type"].get<std::string>() + " event)";
  return "";
}

bool has_drawn_values(const json& scenario) { return any_range(scenario); }

json draw_scenario_values(const json& scenario, uint64_t seed) {
  if (!scenario.is_object()) return scenario;
  Rng rng(derive_seed("scenario-values", seed, 0));
  json out = json::object();
  for (const char* fixed : {"format", "seed"})
    if (scenario.contains(fixed) && any_range(scenario[fixed]))
      throw ScenarioTemplateError(std::string(fixed) + ": cannot be a range (the trial seed comes from eval --seed)");
  for (auto it = scenario.begin(); it != scenario.end(); ++it) {
    if (it.key() != "events") {
      out[it.key()] = draw(it.value(), rng, it.key() + ": ");
      continue;
    }
    const json& events = it.value();
    if (!events.is_array()) {
      out["events"] = events;  // the scenario reader reports it
      continue;
    }
    json drawn = json::array();
    for (size_t k = 0; k < events.size(); ++k) {
      const json& ev = events[k];
      const std::string where = "events[" + std::to_string(k) + "].";
      if (ev.is_object() && ev.contains("type") && any_range(ev["type"]))
        throw ScenarioTemplateError(where + "type: cannot be a range (one event per type; draw its values)");
      if (!ev.is_object()) {
        drawn.push_back(ev);
        continue;
      }
      json e = json::object();
      try {
        for (auto f = ev.begin(); f != ev.end(); ++f) e[f.key()] = draw(f.value(), rng, where + f.key() + ": ");
      } catch (const ScenarioTemplateError& error) {
        throw ScenarioTemplateError(error.what() + event_kind(events, k));
      }
      drawn.push_back(e);
    }
    out["events"] = drawn;
  }
  return out;
}

}  // namespace set
