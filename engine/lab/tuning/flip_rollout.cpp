#include "engine/lab/tuning/flip_rollout.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/random.h"
#include "engine/policy/skill_table.h"

namespace set {

const std::vector<std::string>& flip_failure_classes() {
  static const std::vector<std::string> classes{
      "success",       "not accepted", "fell before the skill", "trunk: step", "trunk: crouch",      "trunk: push",
      "trunk: flight", "trunk: land",  "body in the air",       "not landed",  "fell after landing", "rotation short",
      "rotation over", "heading",      "not in locomotion"};
  return classes;
}

namespace {
double forward_speed(const Sim& sim) {
  const double yaw = trunk_yaw(sim);
  const double* v = sim.data()->qvel;  // free joint: world linear velocity first
  return std::cos(yaw) * v[0] + std::sin(yaw) * v[1];
}
// The name of a robot geom on the floor other than a foot (Sim::non_foot_floor_geom), "" where there is none.
std::string body_on_floor(const Sim& sim) {
  const int geom = sim.non_foot_floor_geom();
  if (geom < 0) return "";
  const char* name = mj_id2name(sim.model(), mjOBJ_GEOM, geom);
  return name ? name : "geom " + std::to_string(geom);
}

}  // namespace

FlipRollout run_flip_rollout(const TrialSetup& setup, Skill skill, const FlipRolloutRange& range, uint64_t seed) {
  const TrialRules& rules = trial_rules(setup.engine.root);
  const FlipConfig& plan = *(setup.policy.*skill_entry(skill).flip);
  Episode episode(setup.engine, setup.policy);
  episode.add_builtin_estimator(setup.estimator);
  episode.reset(seed);
  Rng rng(derive_seed("flip-rollout", seed, 0));
  Command c;
  c.vx = rng.uniform(range.speed[0], range.speed[1]);
  c.yaw_rate = rng.symmetric(range.yaw_rate);
  const double request_time = rng.uniform(range.request_at[0], range.request_at[1]);
  const auto heights = episode.policy().height_range(skill);
  c.jump_height = 0.5 * (heights[0] + heights[1]);
  episode.set_command(c);
  FlipRollout r;
  r.verdict = "fell before the skill";
  const Sim& sim = episode.sim();
  while (sim.time() < request_time) {
    episode.tick();
    if (has_fallen(sim, rules.fall) || episode.diverged()) return r;
  }
  r.speed_at_request = forward_speed(sim);
  r.min_speed_before_push = r.speed_at_request;
  const double yaw_before = trunk_yaw(sim);
  r.accepted = episode.request_skill(skill).empty();
  if (!r.accepted) {
    r.verdict = "not accepted";
    return r;
  }
  FlipTurnMeter meter(skill);
  bool started = false, pushed = false, left_skill = false;
  double landed_at = -1, flight_from = -1;
  std::string last_phase;
  const double watch = 6.0;
  r.verdict = "not landed";
  while (sim.time() < request_time + watch) {
    episode.tick();
    const bool in_skill = episode.policy().state() == StateId::Skill;
    meter.update(sim, in_skill);
    const std::string phase = in_skill ? episode.policy().skill_phase() : "";
    if (in_skill) started = true;
    if (!pushed && (phase.empty() || phase == "step" || phase == "crouch"))
      r.min_speed_before_push = std::min(r.min_speed_before_push, forward_speed(sim));
    if (in_skill && phase != last_phase) {
      if (last_phase == "push") pushed = true;
      if (phase == "flight") flight_from = sim.time();
      if (last_phase == "flight") r.flight_time = sim.time() - flight_from;
      last_phase = phase;
    }
    if (in_skill) {
      r.rotation = meter.rotation();
      r.peak_rotation = std::max(r.peak_rotation, r.rotation);
    }
    if (phase == "push" || (phase == "flight" && sim.time() - flight_from < 0.05)) {
      r.takeoff_vz = std::max(r.takeoff_vz, sim.data()->qvel[2]);
      r.takeoff_rate = std::max(r.takeoff_rate, plan.direction * sim.data()->qvel[3 + plan.axis]);
    }
    if (started && in_skill && landed_at < 0) r.apex = std::max(r.apex, sim.truth().h);
    if (started && !left_skill) {
      left_skill = !in_skill;
      const bool body_down = sim.non_foot_touches_floor();
      const bool airborne = phase == "flight" || phase == "land" || !in_skill;
      (airborne ? r.contact_ticks : r.ground_ticks) += body_down;
      if (body_down && !r.body_contact && !r.ground_contact) {
        r.contact_geom = body_on_floor(sim);
        r.contact_phase = phase.empty() ? "land" : phase;
      }
      (airborne ? r.body_contact : r.ground_contact) |= body_down;
      if (sim.trunk_touches_floor()) {
        r.trunk_contact = true;
        r.verdict = "trunk: " + (phase.empty() ? std::string("land") : phase);
        return r;
      }
    }
    if (started && landed_at < 0 && (!in_skill || phase == "land")) landed_at = sim.time();
    r.upright_after = sim.data()->xmat[9 * sim.index().trunk_body + 8];
    if (has_fallen_outside_skill(episode, rules.fall) || episode.diverged()) {
      if (landed_at >= 0) r.verdict = "fell after landing";
      r.landed = landed_at >= 0;
      return r;
    }
    if (landed_at >= 0 && sim.time() >= landed_at + rules.skill_success.verdict_after_landing) break;
  }
  r.landed = landed_at >= 0;
  r.heading_change = std::abs(wrap_angle(trunk_yaw(sim) - yaw_before));
  if (!r.landed) return r;
  const bool in_locomotion = episode.policy().state() == StateId::Locomotion;
  const std::string verdict = skill_verdict(rules.skill_success, skill, in_locomotion, r.rotation, r.heading_change);
  r.success = verdict == "success";
  r.verdict = verdict != "rotation" ? verdict : r.rotation < 2 * M_PI ? "rotation short" : "rotation over";
  if (r.body_contact && r.success) r.verdict = "body in the air";
  return r;
}

double flip_rollout_reward(const FlipRollout& r, double apex_target) {
  const double turn_error = std::min(std::abs(r.rotation - 2 * M_PI) / (2 * M_PI), 1.0);
  const double apex = std::clamp((r.apex - 0.25) / std::max(apex_target - 0.25, 1e-3), 0.0, 1.0);
  return (r.success && !r.body_contact && !r.trunk_contact ? 1.0 : 0.0) +
         (r.accepted ? 0.4 * std::max(0.0, 1.0 - r.contact_ticks / 50.0) : 0.0) +
         (r.accepted ? 0.15 * std::max(0.0, 1.0 - r.ground_ticks / 50.0) : 0.0) +
         (r.accepted && !r.trunk_contact ? 0.15 : 0.0) + 0.2 * std::clamp(r.min_speed_before_push / 0.8, 0.0, 1.0) +
         (1 - turn_error) + 0.2 * std::max(0.0, r.upright_after) + 0.4 * apex +
         (r.landed && r.verdict != "fell after landing" && r.verdict != "not in locomotion" ? 0.2 : 0.0);
}

}  // namespace set
