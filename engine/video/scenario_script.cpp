#include "engine/video/scenario_script.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "engine/evaluation/scenario_template.h"
#include "engine/perturbation.h"

namespace set::video {

namespace {

std::string direction_text(const std::array<double, 3>& d) {
  static const std::pair<const char*, std::array<double, 3>> kNamed[] = {
      {"forward", {1, 0, 0}}, {"back", {-1, 0, 0}}, {"left", {0, 1, 0}},
      {"right", {0, -1, 0}},  {"up", {0, 0, 1}},    {"down", {0, 0, -1}}};
  for (const auto& [name, v] : kNamed)
    if (std::abs(d[0] - v[0]) < 1e-6 && std::abs(d[1] - v[1]) < 1e-6 && std::abs(d[2] - v[2]) < 1e-6) return name;
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", d[0], d[1], d[2]);
  return buf;
}

// Every event is an object with a known type and a time no earlier than the one before it.
void check_event_types_and_order(const nlohmann::json& events, const std::string& source) {
  auto fail = [&](size_t k, const std::string& what) {
    throw ScenarioError(source + ": events[" + std::to_string(k) + "]" + what + event_kind(events, k));
  };
  double previous = -1;
  for (size_t k = 0; k < events.size(); ++k) {
    const auto& ev = events[k];
    if (!ev.is_object()) fail(k, ": must be an object {\"t\", \"type\", ...}");
    auto type = ev.find("type");
    if (type == ev.end() || !type->is_string()) fail(k, ".type: missing or not a string (command, jump, push, estimator)");
    const std::string name = *type;
    if (name != "command" && name != "jump" && name != "push" && name != "estimator")
      fail(k, ".type: unknown event type '" + name + "' (command, jump, push, estimator)");
    auto t = ev.find("t");
    if (t == ev.end() || !t->is_number()) fail(k, ".t: missing or not a number (s from the scenario start)");
    double at = t->get<double>();
    if (!std::isfinite(at) || at < 0) fail(k, ".t: " + t->dump() + " s is not a time >= 0");
    if (at < previous) {
      char text[160];
      std::snprintf(text, sizeof text, ".t: %g s is before the previous event's %g s; events must be in time order", at,
                    previous);
      fail(k, text);
    }
    previous = at;
  }
}

}  // namespace

void check_scenario_events(const ScenarioScript& script, const CommandRange& range,
                           const std::function<bool(Skill)>& skill_available) {
  const auto& events = script.json.value("events", nlohmann::json::array());
  for (size_t k = 0; k < events.size(); ++k) {
    const std::string where = "events[" + std::to_string(k) + "].";
    session::Request request;
    try {
      request = session::request_from_event(events[k], range, [](const std::string&) { return 0; }, where);
    } catch (const std::exception& e) {
      throw ScenarioError(script.source + ": " + e.what() + event_kind(events, k));
    }
    if (auto* s = std::get_if<session::SkillReq>(&request); s && skill_available && !skill_available(s->skill))
      throw ScenarioError(script.source + ": " + where + "skill: '" + session::skill_name(s->skill) +
                          "' is not available yet in the policy" + event_kind(events, k));
  }
}

ScenarioScript scenario_from_json(const nlohmann::json& file_json, const std::string& source) {
  ScenarioScript s;
  s.source = source;
  auto fail = [&](const std::string& what) { throw ScenarioError(source + ": " + what); };
  if (!file_json.is_object()) fail("must be a JSON object");
  nlohmann::json json = file_json;
  if (has_drawn_values(file_json)) {
    // A template: a fixed run (record, serve) draws its values from the scenario's own seed.
    auto seed = file_json.find("seed");
    uint64_t value_seed = seed != file_json.end() && seed->is_number_unsigned() ? seed->get<uint64_t>() : 0;
    try {
      json = draw_scenario_values(file_json, value_seed);
    } catch (const ScenarioTemplateError& e) {
      fail(e.what());
    }
  }
  s.json = json;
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
    if (init.contains("pose")) {
      const auto& p = init["pose"];
      if (p == "stand")
        s.pose = InitialPose::Stand;
      else if (p == "side")
        s.pose = InitialPose::Side;
      else if (p == "back")
        s.pose = InitialPose::Back;
      else
        fail("initial.pose: must be stand, side or back");
    }
    if (init.contains("state")) {
      const auto& st = init["state"];
      bool found = false;
      for (StateId id : {StateId::Passive, StateId::StandUp, StateId::Stand, StateId::Locomotion, StateId::Recover})
        if (st.is_string() && st == state_name(id)) s.start = id, found = true;
      if (!found) fail("initial.state: must be passive, stand_up, stand, locomotion or recover");
    }
  }
  if (json.contains("estimator")) {
    if (!json["estimator"].is_string()) fail("estimator: must be a string");
    s.estimator = json["estimator"].get<std::string>();
  }
  if (json.contains("events")) {
    if (!json["events"].is_array()) fail("events: must be an array");
    check_event_types_and_order(json["events"], source);
    for (const auto& ev : json["events"])
      if (ev.is_object() && ev.value("type", "") == "estimator" && ev.contains("name") && ev["name"].is_string()) {
        std::string n = ev["name"];
        if (std::find(s.event_estimators.begin(), s.event_estimators.end(), n) == s.event_estimators.end())
          s.event_estimators.push_back(n);
      }
  }
  return s;
}

ScenarioScript read_scenario(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ScenarioError("cannot read scenario '" + file.string() + "'");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw ScenarioError(file.string() + ": not valid JSON: " + e.what());
  }
  return scenario_from_json(j, file.string());
}

ScenarioPlayer::ScenarioPlayer(Episode& episode, const ScenarioScript& script, std::vector<std::string> names)
    : episode_(episode), script_(script), names_(std::move(names)) {
  session::ScenarioRequest r;
  // The recording picks the driver (the scenario's "estimator" is only its default): the parser
  // checks the events alone.
  nlohmann::json events_only = script.json;
  events_only.erase("estimator");
  check_scenario_events(script, episode.policy().config().command_range,
                        [&episode](Skill s) { return episode.policy().skill_available(s); });
  try {
    r = session::parse_scenario(
        events_only, episode.policy().config().command_range,
        [this](const std::string& name) {
          int i = index_of(name);
          if (i < 0) throw std::invalid_argument("estimator '" + name + "' is not loaded in this recording");
          return i;
        },
        [&episode](Skill s) { return episode.policy().skill_available(s); });
  } catch (const std::exception& e) {
    throw ScenarioError(script.source + ": " + e.what());
  }
  events_ = std::move(r.events);
}

int ScenarioPlayer::index_of(const std::string& name) const {
  auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end() && name == "set") it = std::find(names_.begin(), names_.end(), "set:all");
  if (it == names_.end() && name == "set:all") it = std::find(names_.begin(), names_.end(), "set");
  return it == names_.end() ? -1 : static_cast<int>(it - names_.begin());
}

void ScenarioPlayer::reset(std::optional<uint64_t> seed_override) {
  episode_.reset(seed_override.value_or(script_.seed), script_.pose, script_.start);
  start_time_ = episode_.sim().time();
  next_ = 0;
  last_event_.clear();
  last_event_time_ = -1;
  refusals_.clear();
}

double ScenarioPlayer::scenario_time() const { return episode_.sim().time() - start_time_; }

void ScenarioPlayer::apply_due() {
  double t = scenario_time();
  while (next_ < events_.size() && events_[next_].at("t").get<double>() <= t + 1e-9) {
    const auto& event = events_[next_++];
    apply(session::request_from_event(event, episode_.policy().config().command_range,
                                      [this](const std::string& name) { return index_of(name); }));
  }
}

std::vector<TelemetryRow> ScenarioPlayer::advance_to(double t) {
  std::vector<TelemetryRow> rows;
  const double dt = episode_.policy().dt();
  // The first tick boundary at or after t (half a tick of slack against rounding).
  while (scenario_time() < t - 0.5 * dt) {
    apply_due();
    if (episode_.tick()) rows.push_back(episode_.last_row());
  }
  apply_due();
  return rows;
}

void ScenarioPlayer::apply(const session::Request& request) {
  // The same effects as session::Session::apply (engine/session/session.cpp), on our episode.
  const double t = scenario_time();
  char text[160] = "";
  if (auto* r = std::get_if<session::CommandRequest>(&request)) {
    Command c = episode_.command();
    c.vx = r->command.vx, c.vy = r->command.vy, c.yaw_rate = r->command.yaw_rate;
    std::string clamped = episode_.set_command(c);
    std::snprintf(text, sizeof text, "command vx %.2f vy %.2f yaw %.2f", c.vx, c.vy, c.yaw_rate);
    if (!clamped.empty()) refusals_.push_back("t " + std::to_string(t) + " s: command: " + clamped);
  } else if (auto* r = std::get_if<session::SkillReq>(&request)) {
    Command c = episode_.command();
    if (r->height > 0) c.jump_height = r->height;
    episode_.set_command(c);
    std::string why = episode_.request_skill(r->skill);
    if (why.empty()) {
      std::snprintf(text, sizeof text, "%s to %.2f m", session::skill_name(r->skill), c.jump_height);
    } else {
      std::snprintf(text, sizeof text, "%s refused: %s", session::skill_name(r->skill), why.c_str());
      char when[32];
      std::snprintf(when, sizeof when, "t %.2f s: ", t);
      refusals_.push_back(when + std::string(session::skill_name(r->skill)) + ": " + why);
    }
  } else if (auto* r = std::get_if<session::PushReq>(&request)) {
    Sim& sim = episode_.sim();
    const session::PushRequest& p = r->push;
    sim.push(session::to_engine_push(p, sim));
    std::snprintf(text, sizeof text, "push %.1f %s %s", p.magnitude,
                  p.kind == session::PushKind::VelocityChange ? "m/s" : "N", direction_text(p.direction).c_str());
  } else if (auto* r = std::get_if<session::EstimatorRequest>(&request)) {
    episode_.set_driver(r->index);
    std::snprintf(text, sizeof text, "driver -> %s", names_[r->index].c_str());
  }
  last_event_ = text;
  last_event_time_ = t;
}

}  // namespace set::video
