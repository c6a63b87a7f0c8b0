#include "engine/scenario/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "common/json_text.h"
#include "engine/scenario/scenario_template.h"

namespace set {

namespace {

constexpr std::pair<InitialPose, const char*> kPoses[] = {
    {InitialPose::Stand, "stand"}, {InitialPose::Side, "side"}, {InitialPose::Back, "back"}};

const char* pose_name(InitialPose pose) {
  for (const auto& [p, name] : kPoses)
    if (p == pose) return name;
  return "stand";
}

InitialPose pose_from_json(const nlohmann::json& p, const std::function<void(const std::string&)>& fail) {
  for (const auto& [pose, name] : kPoses)
    if (p.is_string() && p == name) return pose;
  fail("initial.pose: must be stand, side or back");
  return InitialPose::Stand;
}

StateId state_from_json(const nlohmann::json& st, const std::function<void(const std::string&)>& fail) {
  for (StateId id : {StateId::Passive, StateId::StandUp, StateId::Stand, StateId::Locomotion, StateId::Recover})
    if (st.is_string() && st == state_name(id)) return id;
  fail("initial.state: must be passive, stand_up, stand, locomotion or recover");
  return StateId::StandUp;
}

// Every event: an object with a known type, a time no earlier than the one before it, and values
// in range. Errors end with the event's kind: " (in a push event)".
std::vector<TimedRequest> events_from_json(const nlohmann::json& events, const CommandRange& range,
                                           const std::string& prefix) {
  std::vector<TimedRequest> out;
  double previous = -1;
  bool skill_before = false;
  for (size_t k = 0; k < events.size(); ++k) {
    const std::string at = "events[" + std::to_string(k) + "]";
    auto fail = [&](const std::string& what) { throw ScenarioError(prefix + at + what + event_kind(events, k)); };
    const auto& ev = events[k];
    if (!ev.is_object()) fail(": must be an object {\"t\", \"type\", ...}");
    auto type = ev.find("type");
    if (type == ev.end() || !type->is_string()) fail(".type: missing or not a string (command, jump, push, estimator)");
    const std::string name = *type;
    if (name != "command" && name != "jump" && name != "push" && name != "estimator")
      fail(".type: unknown event type '" + name + "' (command, jump, push, estimator)");
    TimedRequest event;
    auto t = ev.find("t");
    auto after = ev.find("after_landing");
    if (t != ev.end() && after != ev.end())
      fail(
          ".after_landing: give t (s from the scenario start) or after_landing (s after the previous landing), "
          "not both");
    if (after != ev.end()) {
      if (!after->is_number()) fail(".after_landing: must be a number (s after the previous skill's landing)");
      const double delay = after->get<double>();
      if (!std::isfinite(delay) || delay < 0 || delay > kMaxAfterLanding)
        fail(".after_landing: " + after->dump() + " s is outside [0, " +
             std::to_string(static_cast<int>(kMaxAfterLanding)) + "] s");
      if (!skill_before) fail(".after_landing: no jump event before it, so no landing to count from");
      event.after_landing = delay;
    } else {
      if (t == ev.end() || !t->is_number())
        fail(
            ".t: missing or not a number (s from the scenario start; or after_landing: s after the previous "
            "skill's landing)");
      event.t = t->get<double>();
      if (!std::isfinite(event.t) || event.t < 0) fail(".t: " + t->dump() + " s is not a time >= 0");
      if (event.t < previous) {
        char text[160];
        std::snprintf(text, sizeof text, ".t: %g s is before the previous event's %g s; events must be in time order",
                      event.t, previous);
        fail(text);
      }
      previous = event.t;
    }
    try {
      event.request = request_from_json(ev, range, at + ".");
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(prefix + e.what() + event_kind(events, k));
    }
    skill_before |= std::holds_alternative<SkillRequest>(event.request);
    out.push_back(std::move(event));
  }
  return out;
}

}  // namespace

std::vector<std::string> Scenario::event_estimators() const {
  std::vector<std::string> names;
  for (const auto& e : events)
    if (auto* r = std::get_if<EstimatorRequest>(&e.request))
      if (std::find(names.begin(), names.end(), r->name) == names.end()) names.push_back(r->name);
  return names;
}

std::vector<std::pair<double, Skill>> Scenario::skill_requests() const {
  std::vector<std::pair<double, Skill>> out;
  for (const auto& e : events)
    if (auto* r = std::get_if<SkillRequest>(&e.request)) out.emplace_back(e.after_landing ? -1.0 : e.t, r->skill);
  return out;
}

Scenario parse_scenario(const nlohmann::json& file_json, const CommandRange& range, const std::string& source) {
  Scenario s;
  s.source = source;
  const std::string prefix = source.empty() ? "" : source + ": ";
  auto fail = [&](const std::string& what) { throw ScenarioError(prefix + what); };
  if (!file_json.is_object()) fail("must be a JSON object");
  static const char* kKeys[] = {"format", "name",      "description", "seed",  "duration",
                                "randomization", "initial", "estimator", "events"};
  for (auto it = file_json.begin(); it != file_json.end(); ++it)
    if (std::none_of(std::begin(kKeys), std::end(kKeys), [&](const char* k) { return it.key() == k; }))
      fail(it.key() + ": unknown field (format, name, description, seed, duration, randomization, initial, "
                      "estimator, events)");
  nlohmann::json json = file_json;
  if (has_drawn_values(file_json)) {
    // A template: one fixed run (record, serve) draws its values from the scenario's own seed.
    auto seed = file_json.find("seed");
    uint64_t value_seed = seed != file_json.end() && seed->is_number_unsigned() ? seed->get<uint64_t>() : 0;
    try {
      json = draw_scenario_values(file_json, value_seed);
    } catch (const ScenarioTemplateError& e) {
      fail(e.what());
    }
  }
  for (const char* key : {"format", "name", "description"})
    if (json.contains(key)) {
      if (!json[key].is_string()) fail(std::string(key) + ": must be a string");
    }
  s.format = json.value("format", s.format);
  s.name = json.value("name", "");
  s.description = json.value("description", "");

  auto seed = json.find("seed");
  if (seed == json.end() || !seed->is_number_integer() || (!seed->is_number_unsigned() && seed->get<int64_t>() < 0))
    fail("seed: missing or not a non-negative integer");
  s.seed = seed->get<uint64_t>();

  auto duration = json.find("duration");
  if (duration == json.end()) fail("duration: missing (the scenario's length in seconds of sim time)");
  if (!duration->is_number()) fail("duration: must be a number (s)");
  s.duration = duration->get<double>();
  if (!std::isfinite(s.duration) || s.duration <= 0 || s.duration > 3600)
    fail("duration: " + duration->dump() + " is outside (0, 3600] s");

  if (json.contains("randomization")) {
    if (!json["randomization"].is_boolean()) fail("randomization: must be true or false");
    s.randomization = json["randomization"].get<bool>();
  }
  if (json.contains("initial")) {
    const auto& init = json["initial"];
    if (!init.is_object()) fail("initial: must be an object {\"pose\", \"state\"}");
    for (auto it = init.begin(); it != init.end(); ++it)
      if (it.key() != "pose" && it.key() != "state") fail("initial." + it.key() + ": unknown field (pose, state)");
    if (init.contains("pose")) s.pose = pose_from_json(init["pose"], fail);
    if (init.contains("state")) s.start = state_from_json(init["state"], fail);
  }
  if (json.contains("estimator")) {
    if (!json["estimator"].is_string()) fail("estimator: must be a string");
    s.estimator = json["estimator"].get<std::string>();
  }
  if (json.contains("events")) {
    if (!json["events"].is_array()) fail("events: must be an array");
    s.events = events_from_json(json["events"], range, prefix);
  }
  return s;
}

nlohmann::json read_scenario_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ScenarioError("cannot read scenario '" + file.string() + "'");
  try {
    return parse_json(in);
  } catch (const std::exception& e) {
    throw ScenarioError(file.string() + ": not valid JSON: " + e.what());
  }
}

Scenario read_scenario(const std::filesystem::path& file, const CommandRange& range) {
  return parse_scenario(read_scenario_json(file), range, file.string());
}

nlohmann::json to_json(const Scenario& s) {
  nlohmann::json j = {{"format", s.format}};
  if (!s.name.empty()) j["name"] = s.name;
  if (!s.description.empty()) j["description"] = s.description;
  j["seed"] = s.seed;
  j["duration"] = s.duration;
  if (s.randomization) j["randomization"] = *s.randomization;
  j["initial"] = {{"pose", pose_name(s.pose)}, {"state", state_name(s.start)}};
  if (!s.estimator.empty()) j["estimator"] = s.estimator;
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : s.events) {
    nlohmann::json event = e.after_landing ? nlohmann::json{{"after_landing", *e.after_landing}}
                                           : nlohmann::json{{"t", e.t}};
    event.update(to_json(e.request));
    events.push_back(std::move(event));
  }
  j["events"] = std::move(events);
  return j;
}

void check_skills(const Scenario& scenario, const std::function<bool(Skill)>& available) {
  for (size_t k = 0; k < scenario.events.size(); ++k)
    if (auto* r = std::get_if<SkillRequest>(&scenario.events[k].request); r && !available(r->skill))
      throw ScenarioError(scenario.source + ": events[" + std::to_string(k) + "].skill: '" + skill_name(r->skill) +
                          "' is not available yet in the policy (in a jump event)");
}

std::filesystem::path resolve_scenario(const std::filesystem::path& scenario, const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (scenario.empty() || fs::exists(scenario, ec) || scenario.is_absolute()) return scenario;
  if (fs::exists(root / scenario, ec)) return root / scenario;
  if (!scenario.has_parent_path()) {
    fs::path named = root / "configs" / "scenarios" / scenario;
    if (!named.has_extension()) named += ".json";
    if (fs::exists(named, ec)) return named;
  }
  return scenario;
}

}  // namespace set
