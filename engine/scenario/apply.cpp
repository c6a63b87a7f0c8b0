#include "engine/scenario/apply.h"

#include <cmath>
#include <cstdio>

#include "engine/robot/estimator_factory.h"

namespace set {

namespace {

// The name of a named direction (named_push_direction's), else the vector.
std::string direction_text(const std::array<double, 3>& d) {
  for (const char* name : {"forward", "back", "left", "right", "up", "down"}) {
    const std::array<double, 3> v = *named_push_direction(name);
    if (std::abs(d[0] - v[0]) < 1e-6 && std::abs(d[1] - v[1]) < 1e-6 && std::abs(d[2] - v[2]) < 1e-6) return name;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", d[0], d[1], d[2]);
  return buf;
}

}  // namespace

Applied apply(Episode& episode, const Request& request, const std::vector<std::string>& estimator_names) {
  Applied a;
  a.effective = request;
  char text[160] = "";
  if (auto* r = std::get_if<CommandRequest>(&request)) {
    Command c = episode.command();
    c.vx = r->command.vx, c.vy = r->command.vy, c.yaw_rate = r->command.yaw_rate;
    if (r->jump_height) c.jump_height = *r->jump_height;
    a.reason = episode.set_command(c);
    if (!a.reason.empty()) a.outcome = Outcome::Clamped;
    std::snprintf(text, sizeof text, "command vx %.2f vy %.2f yaw %.2f", c.vx, c.vy, c.yaw_rate);
  } else if (auto* r = std::get_if<SkillRequest>(&request)) {
    const double height = r->height >= 0 ? r->height : episode.policy().default_height(r->skill);
    a.effective = SkillRequest{r->skill, height};
    a.reason = episode.request_skill(r->skill, height);
    if (a.reason.empty()) {
      std::snprintf(text, sizeof text, "%s to %.2f m", skill_name(r->skill), height);
    } else {
      a.outcome = Outcome::Refused;
      std::snprintf(text, sizeof text, "%s refused: %s", skill_name(r->skill), a.reason.c_str());
    }
  } else if (auto* p = std::get_if<PushRequest>(&request)) {
    Sim& sim = episode.sim();
    const Push push = to_engine_push(*p, sim);
    const double under_way = sim.pending_push_impulse();  // N·s
    const double asked = force_magnitude(push) * push.duration;
    if (under_way + asked > Limits::kPushImpulseMax * (1 + 1e-9)) {
      a.outcome = Outcome::Refused;
      std::snprintf(text, sizeof text, "pushes under way and this one: %.1f N·s, above %.0f N·s at once",
                    under_way + asked, Limits::kPushImpulseMax);
      a.reason = text;
      std::snprintf(text, sizeof text, "push refused: %.1f N·s under way", under_way);
    } else {
      sim.push(push);
      std::snprintf(text, sizeof text, "push %.1f %s %s", p->magnitude,
                    p->kind == PushKind::VelocityChange ? "m/s" : "N", direction_text(p->direction).c_str());
    }
  } else if (auto* r = std::get_if<EstimatorRequest>(&request)) {
    const int index = index_of_estimator(estimator_names, r->name);
    if (index < 0) {
      a.outcome = Outcome::Refused;
      a.reason = "estimator '" + r->name + "' is not loaded";
      std::snprintf(text, sizeof text, "driver -> %s refused: not loaded", r->name.c_str());
    } else {
      episode.set_driver(index);
      a.effective = EstimatorRequest{estimator_names[index]};
      std::snprintf(text, sizeof text, "driver -> %s", estimator_names[index].c_str());
    }
  }
  a.text = text;
  return a;
}

}  // namespace set
