#include "engine/session/requests.h"

#include "engine/sim.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace set::session {

namespace {

std::string range_text(double lo, double hi, const char* unit) {
  std::ostringstream s;
  s << "[" << lo << ", " << hi << "]" << (*unit ? " " : "") << unit;
  return s.str();
}

void check_range(double v, double lo, double hi, const std::string& field, const char* unit) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream s;
    s << field << ": " << v << " is outside " << range_text(lo, hi, unit);
    throw std::invalid_argument(s.str());
  }
}

double number_at(const nlohmann::json& j, const std::string& key, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end()) throw std::invalid_argument(where + key + ": missing");
  if (!it->is_number()) throw std::invalid_argument(where + key + ": must be a number");
  return it->get<double>();
}

void allow_only(const nlohmann::json& j, std::initializer_list<const char*> keys, const std::string& where) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = std::any_of(keys.begin(), keys.end(), [&](const char* k) { return it.key() == k; });
    if (!known) throw std::invalid_argument(where + it.key() + ": unknown field");
  }
}

}  // namespace

std::optional<std::array<double, 3>> named_push_direction(const std::string& name) {
  if (name == "front" || name == "forward") return std::array<double, 3>{1, 0, 0};
  if (name == "back" || name == "backward") return std::array<double, 3>{-1, 0, 0};
  if (name == "left") return std::array<double, 3>{0, 1, 0};
  if (name == "right") return std::array<double, 3>{0, -1, 0};
  if (name == "up") return std::array<double, 3>{0, 0, 1};
  if (name == "down") return std::array<double, 3>{0, 0, -1};
  return std::nullopt;
}

const char* skill_name(Skill skill) {
  switch (skill) {
    case Skill::Jump:
      return "jump";
    case Skill::Backflip:
      return "backflip";
    case Skill::Sideflip:
      return "sideflip";
    case Skill::None:
      break;
  }
  return "none";
}

std::optional<Skill> skill_from_name(const std::string& name) {
  for (Skill s : {Skill::Jump, Skill::Backflip, Skill::Sideflip})
    if (name == skill_name(s)) return s;
  return std::nullopt;
}

CommandRequest make_command_request(double vx, double vy, double yaw_rate, const CommandRange& range,
                                    const std::string& where) {
  check_range(vx, range.vx_lo, range.vx_hi, where + "vx", "m/s");
  check_range(vy, -range.vy, range.vy, where + "vy", "m/s");
  check_range(yaw_rate, -range.yaw_rate, range.yaw_rate, where + "yaw_rate", "rad/s");
  CommandRequest r;
  r.command.vx = vx, r.command.vy = vy, r.command.yaw_rate = yaw_rate;
  return r;
}

PushRequest validated_push(PushRequest push, const std::string& where) {
  if (push.kind == PushKind::VelocityChange)
    check_range(push.magnitude, 0, Limits::kPushDvMax, where + "dv", "m/s");
  else
    check_range(push.magnitude, 0, Limits::kPushForceMax, where + "force", "N");
  check_range(push.duration, Limits::kPushDurationMin, Limits::kPushDurationMax, where + "duration", "s");
  double n = 0;
  for (double d : push.direction) {
    if (!std::isfinite(d)) throw std::invalid_argument(where + "direction: entries must be finite numbers");
    n += d * d;
  }
  n = std::sqrt(n);
  if (n < 1e-9) throw std::invalid_argument(where + "direction: must not be zero");
  for (double& d : push.direction) d /= n;
  return push;
}

Request request_from_event(const nlohmann::json& event, const CommandRange& range, const EstimatorLookup& estimator,
                           const std::string& where) {
  if (!event.is_object()) throw std::invalid_argument(where + "must be an object");
  auto type_it = event.find("type");
  if (type_it == event.end() || !type_it->is_string())
    throw std::invalid_argument(where + "type: missing or not a string");
  std::string type = *type_it;
  if (type == "command") {
    allow_only(event, {"t", "type", "vx", "vy", "yaw_rate"}, where);
    auto opt = [&](const char* k) { return event.contains(k) ? number_at(event, k, where) : 0.0; };
    return make_command_request(opt("vx"), opt("vy"), opt("yaw_rate"), range, where);
  }
  if (type == "jump") {
    allow_only(event, {"t", "type", "skill", "height"}, where);
    auto s = event.find("skill");
    if (s == event.end() || !s->is_string() || !skill_from_name(*s))
      throw std::invalid_argument(where + "skill: must be jump, backflip or sideflip");
    double h = -1;
    if (event.contains("height")) {
      h = number_at(event, "height", where);
      check_range(h, Limits::kJumpHeightMin, Limits::kJumpHeightMax, where + "height", "m");
    }
    return SkillReq{*skill_from_name(*s), h};
  }
  if (type == "push") {
    allow_only(event, {"t", "type", "dv", "force", "direction", "duration", "frame"}, where);
    PushRequest p;
    if (event.contains("frame")) {
      const auto& f = event["frame"];
      if (!f.is_string() || (f != "heading" && f != "world"))
        throw std::invalid_argument(where + "frame: must be heading (default) or world");
      p.world_frame = f == "world";
    }
    if (event.contains("dv") == event.contains("force"))
      throw std::invalid_argument(where + "dv: give exactly one of dv (m/s) or force (N)");
    p.kind = event.contains("dv") ? PushKind::VelocityChange : PushKind::Force;
    p.magnitude = number_at(event, p.kind == PushKind::VelocityChange ? "dv" : "force", where);
    if (event.contains("duration")) p.duration = number_at(event, "duration", where);
    const auto& d = event.value("direction", nlohmann::json("front"));
    if (d.is_string()) {
      auto named = named_push_direction(d);
      if (!named) throw std::invalid_argument(where + "direction: unknown name (front, back, left, right, up, down)");
      p.direction = *named;
    } else if (d.is_array() && d.size() == 3 &&
               std::all_of(d.begin(), d.end(), [](auto& x) { return x.is_number(); })) {
      for (int i = 0; i < 3; ++i) p.direction[i] = d[i].template get<double>();
    } else {
      throw std::invalid_argument(where + "direction: must be [x, y, z] or a name");
    }
    return PushReq{validated_push(p, where)};
  }
  if (type == "estimator") {
    allow_only(event, {"t", "type", "name"}, where);
    auto n = event.find("name");
    if (n == event.end() || !n->is_string()) throw std::invalid_argument(where + "name: missing or not a string");
    int index = estimator(*n);
    if (index < 0) throw std::invalid_argument(where + "name: estimator '" + n->get<std::string>() + "' is not loaded");
    return EstimatorRequest{index};
  }
  throw std::invalid_argument(where + "type: '" + type + "' is not one of command, jump, push, estimator");
}

ScenarioRequest parse_scenario(const nlohmann::json& scenario, const CommandRange& range,
                               const EstimatorLookup& estimator, const std::function<bool(Skill)>& skill_available) {
  if (!scenario.is_object()) throw std::invalid_argument("scenario: must be a JSON object");
  allow_only(scenario,
             {"format", "seed", "duration", "randomization", "initial", "estimator", "events", "name", "description"},
             "scenario: ");
  ScenarioRequest r;
  auto seed = scenario.find("seed");
  if (seed == scenario.end() || !seed->is_number_integer() || (!seed->is_number_unsigned() && seed->get<int64_t>() < 0))
    throw std::invalid_argument("seed: missing or not a non-negative integer");
  r.seed = seed->get<uint64_t>();
  if (scenario.contains("estimator")) {
    const auto& e = scenario["estimator"];
    if (!e.is_string()) throw std::invalid_argument("estimator: must be a string");
    int i = estimator(e);
    if (i < 0) throw std::invalid_argument("estimator: '" + e.get<std::string>() + "' is not loaded");
    r.driver = i;
  }
  const auto& events = scenario.value("events", nlohmann::json::array());
  if (!events.is_array()) throw std::invalid_argument("events: must be an array");
  for (size_t k = 0; k < events.size(); ++k) {
    std::string where = "events[" + std::to_string(k) + "].";
    const auto& ev = events[k];
    if (!ev.is_object()) throw std::invalid_argument(where.substr(0, where.size() - 1) + ": must be an object");
    double t = number_at(ev, "t", where);
    check_range(t, 0, 86400, where + "t", "s");
    Request req = request_from_event(ev, range, estimator, where);
    if (auto* s = std::get_if<SkillReq>(&req); s && !skill_available(s->skill))
      throw std::invalid_argument(where + "skill: '" + skill_name(s->skill) + "' is not available yet in the policy");
    r.events.push_back(ev);
  }
  std::stable_sort(r.events.begin(), r.events.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a["t"].get<double>() < b["t"].get<double>();
  });
  return r;
}

Push to_engine_push(const PushRequest& p, const Sim& sim) {
  const double* R = sim.data()->xmat + 9 * sim.index().trunk_body;
  double yaw = p.world_frame ? 0.0 : std::atan2(R[3], R[0]), c = std::cos(yaw), s = std::sin(yaw);
  std::array<double, 3> world{c * p.direction[0] - s * p.direction[1], s * p.direction[0] + c * p.direction[1],
                              p.direction[2]};
  if (p.kind == PushKind::VelocityChange) {
    std::array<double, 3> dv{};
    for (int i = 0; i < 3; ++i) dv[i] = p.magnitude * world[i];
    return push_for_velocity_change(dv, sim.total_mass(), sim.time(), p.duration);
  }
  Push push;
  for (int i = 0; i < 3; ++i) push.force[i] = p.magnitude * world[i];
  push.start = sim.time();
  push.duration = p.duration;
  return push;
}

}  // namespace set::session
