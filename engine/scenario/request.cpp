#include "engine/scenario/request.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "engine/policy/skill_table.h"
#include "engine/robot/sim.h"

namespace set {

namespace {

void check_range(double v, double lo, double hi, const std::string& field, const char* unit) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream s;
    s << field << ": " << v << " is outside [" << lo << ", " << hi << "]" << (*unit ? " " : "") << unit;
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

PushRequest push_from_json(const nlohmann::json& event, const std::string& where) {
  allow_only(event, {"t", "after_landing", "type", "dv", "force", "direction", "duration", "frame"}, where);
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
  } else if (d.is_array() && d.size() == 3 && std::all_of(d.begin(), d.end(), [](auto& x) { return x.is_number(); })) {
    for (int i = 0; i < 3; ++i) p.direction[i] = d[i].template get<double>();
  } else {
    throw std::invalid_argument(where + "direction: must be [x, y, z] or a name");
  }
  return validated_push(p, where);
}

// A jump-height target within the limits (none: keep the episode's current target).
std::optional<double> check_jump_height(std::optional<double> height, const std::string& where) {
  if (height) check_range(*height, Limits::kJumpHeightMin, Limits::kJumpHeightMax, where + "height", "m");
  return height;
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
  if (push.kind == PushKind::Force && push.magnitude * push.duration > Limits::kPushImpulseMax) {
    char text[200];
    std::snprintf(text, sizeof text, "force × duration = %.4g N·s is above %.4g N·s", push.magnitude * push.duration,
                  Limits::kPushImpulseMax);
    throw std::invalid_argument(where + "force: " + text);
  }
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

SkillRequest make_skill_request(Skill skill, std::optional<double> height, const std::string& where) {
  check_jump_height(height, where);
  return SkillRequest{skill, height.value_or(-1)};
}

Request request_from_json(const nlohmann::json& event, const CommandRange& range, const std::string& where) {
  if (!event.is_object()) throw std::invalid_argument(where + "must be an object");
  auto type_it = event.find("type");
  if (type_it == event.end() || !type_it->is_string())
    throw std::invalid_argument(where + "type: missing or not a string");
  const std::string type = *type_it;
  if (type == "command") {
    allow_only(event, {"t", "after_landing", "type", "vx", "vy", "yaw_rate", "height"}, where);
    auto opt = [&](const char* k) { return event.contains(k) ? number_at(event, k, where) : 0.0; };
    CommandRequest r = make_command_request(opt("vx"), opt("vy"), opt("yaw_rate"), range, where);
    if (event.contains("height")) r.jump_height = check_jump_height(number_at(event, "height", where), where);
    return r;
  }
  if (type == "jump") {
    allow_only(event, {"t", "after_landing", "type", "skill", "height"}, where);
    auto s = event.find("skill");
    if (s == event.end() || !s->is_string() || !skill_from_name(*s))
      throw std::invalid_argument(where + "skill: must be " + skill_choices());
    std::optional<double> height;
    if (event.contains("height")) height = number_at(event, "height", where);
    return make_skill_request(*skill_from_name(*s), height, where);
  }
  if (type == "push") return push_from_json(event, where);
  if (type == "estimator") {
    allow_only(event, {"t", "after_landing", "type", "name"}, where);
    auto n = event.find("name");
    if (n == event.end() || !n->is_string()) throw std::invalid_argument(where + "name: missing or not a string");
    return EstimatorRequest{*n};
  }
  throw std::invalid_argument(where + "type: '" + type + "' is not one of command, jump, push, estimator");
}

nlohmann::json to_json(const Request& request) {
  if (auto* r = std::get_if<CommandRequest>(&request)) {
    nlohmann::json j = {
        {"type", "command"}, {"vx", r->command.vx}, {"vy", r->command.vy}, {"yaw_rate", r->command.yaw_rate}};
    if (r->jump_height) j["height"] = *r->jump_height;
    return j;
  }
  if (auto* r = std::get_if<SkillRequest>(&request)) {
    nlohmann::json j = {{"type", "jump"}, {"skill", skill_name(r->skill)}};
    if (r->height >= 0) j["height"] = r->height;
    return j;
  }
  if (auto* p = std::get_if<PushRequest>(&request))
    return {{"type", "push"},
            {p->kind == PushKind::VelocityChange ? "dv" : "force", p->magnitude},
            {"direction", p->direction},
            {"duration", p->duration},
            {"frame", p->world_frame ? "world" : "heading"}};
  return {{"type", "estimator"}, {"name", std::get<EstimatorRequest>(request).name}};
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

}  // namespace set
