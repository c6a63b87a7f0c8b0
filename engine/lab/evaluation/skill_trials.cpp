#include "engine/lab/evaluation/skill_trials.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "common/random.h"
#include "engine/lab/evaluation/skill_suite_config.h"
#include "engine/policy/skill_table.h"

namespace set {

double trunk_yaw(const Sim& sim) {
  const double* R = sim.data()->xmat + 9 * sim.index().trunk_body;
  return std::atan2(R[3], R[0]);
}

double wrap_angle(double a) { return std::remainder(a, 2 * M_PI); }

void FlipTurnMeter::update(const Sim& sim, bool counting) {
  const double* R = sim.data()->xmat + 9 * sim.index().trunk_body;
  const double pitch = std::atan2(-R[6], R[8]), roll = std::atan2(R[7], R[8]);
  if (counting)
    turn_ += skill_ == Skill::Backflip   ? wrap_angle(pitch - last_pitch_)
             : skill_ == Skill::Sideflip ? wrap_angle(roll - last_roll_)
                                         : 0.0;
  last_pitch_ = pitch;
  last_roll_ = roll;
}

void TakeoffContactMeter::update(const Sim& sim, bool in_skill, const char* phase) {
  if (landed_) return;
  const bool flying = in_skill && std::string_view(phase) == "flight";
  if (!airborne_) {
    if (!flying) return;
    airborne_ = true;
    takeoff_at_ = sim.time();
  }
  if (!flying && touchdown_at_ < 0) touchdown_at_ = sim.time();
  if (!in_skill) {
    landed_ = true;
    return;
  }
  touched_ |= sim.non_foot_touches_floor();
}

const char* skill_verdict(const SkillSuccessRule& rule, Skill skill, bool in_locomotion, double rotation,
                          double heading_change, bool body_contact) {
  if (!in_locomotion) return "not in locomotion";
  if (body_contact) return "body on the floor";
  if (is_flip(skill) && std::abs(rotation - 2 * M_PI) > rule.turn_tolerance) return "rotation";
  if (std::abs(heading_change) > rule.heading_tolerance) return "heading";
  return "success";
}

bool skill_succeeded(const SkillSuccessRule& rule, Skill skill, bool in_locomotion, double rotation,
                     double heading_change, bool body_contact) {
  return std::string_view(skill_verdict(rule, skill, in_locomotion, rotation, heading_change, body_contact)) ==
         "success";
}

namespace {

// Both trials' run-up: a running speed drawn from the suite's run_speed (or the one given: the
// draw is made either way, so the other draws stay the same) and an apex target from the
// skill's range (cmd[3] of o in the run-up too); returns the request time, drawn from the suite's
// request_at, and the target.
struct RunUp {
  double request_at = 0, target = 0;  // s, m
};
RunUp start_running(const SkillSuiteConfig& suite, Episode& episode, Skill skill, Rng& rng,
                    std::optional<double> speed = std::nullopt) {
  Command c;
  c.vx = rng.uniform(suite.run_speed[0], suite.run_speed[1]);
  if (speed) c.vx = *speed;
  const auto range = episode.policy().height_range(skill);
  c.jump_height = rng.uniform(range[0], range[1]);
  episode.set_command(c);
  return {rng.uniform(suite.request_at[0], suite.request_at[1]), c.jump_height};
}

}  // namespace

SkillTrialResult run_skill_trial(const TrialSetup& setup, Skill skill, uint64_t seed, std::optional<double> speed) {
  const SkillSuiteConfig& suite = skill_suite_config(setup.engine.root);
  const TrialRules& rules = trial_rules(setup.engine.root);
  Episode episode(setup.engine, setup.policy);
  episode.add_builtin_estimator(setup.estimator);
  episode.reset(seed);
  Rng rng(derive_seed("skill-trial", seed, 0));
  SkillTrialResult r;
  const RunUp run_up = start_running(suite, episode, skill, rng, speed);
  const double request_time = run_up.request_at;
  r.speed = episode.command().vx;
  r.target = run_up.target;
  const Sim& sim = episode.sim();
  while (sim.time() < request_time) {
    episode.tick();
    if (has_fallen(sim, rules.fall) || episode.diverged()) return r;
  }
  const double yaw_before = trunk_yaw(sim);
  r.accepted = episode.request_skill(skill, r.target).empty();
  if (!r.accepted) return r;
  double landed_at = -1;
  FlipTurnMeter meter(skill);
  TakeoffContactMeter contact;
  bool started = false;
  while (sim.time() < request_time + suite.watch) {
    bool row = episode.tick();
    if (row && episode.last_row().reset_triggered) ++r.reset_triggers;
    const bool in_skill = episode.policy().state() == StateId::Skill;
    meter.update(sim, in_skill);
    contact.update(sim, in_skill, episode.policy().skill_phase());
    r.trunk_contact = contact.touched();
    if (in_skill) {
      started = true;
      r.rotation = meter.rotation();
      if (landed_at < 0) r.apex = std::max(r.apex, sim.truth().h);  // between the start and the landing
    }
    if (started && landed_at < 0 && episode.policy().state() != StateId::Skill) landed_at = sim.time();
    if (started && landed_at < 0 && std::string(episode.policy().skill_phase()) == "land") landed_at = sim.time();
    r.upright_after = sim.data()->xmat[9 * sim.index().trunk_body + 8];
    if (has_fallen_outside_skill(episode, rules.fall) || episode.diverged()) return r;
    if (landed_at >= 0 && sim.time() >= landed_at + rules.skill_success.verdict_after_landing) break;
  }
  r.landed = landed_at >= 0;
  r.heading_change = std::abs(wrap_angle(trunk_yaw(sim) - yaw_before));
  r.success = r.landed && skill_succeeded(rules.skill_success, skill, episode.policy().state() == StateId::Locomotion,
                                          r.rotation, r.heading_change, r.trunk_contact);
  return r;
}

FailedFlipResult run_failed_flip_trial(const TrialSetup& setup, Skill skill, uint64_t seed) {
  if (!is_flip(skill))
    throw std::invalid_argument(std::string("a failed-flip trial needs a flip, not ") + skill_name(skill));
  const SkillSuiteConfig& suite = skill_suite_config(setup.engine.root);
  const SkillSuiteConfig::FailedFlip& plan = suite.failed_flip;
  const FallRule& fall = trial_rules(setup.engine.root).fall;
  Episode episode(setup.engine, setup.policy);
  episode.add_builtin_estimator(setup.estimator);
  episode.reset(seed);
  Rng rng(derive_seed("failed-flip-trial", seed, 0));
  const RunUp run_up = start_running(suite, episode, skill, rng);
  const double request_time = run_up.request_at;
  Sim& sim = episode.sim();
  FailedFlipResult r;
  while (sim.time() < request_time) episode.tick();
  if (!episode.request_skill(skill, run_up.target).empty()) return r;
  const FlipConfig& flip = *(setup.policy.*skill_entry(skill).flip);
  const double h_walk = setup.policy.stand.h_walk;
  double fell_at = 0;
  LyingClock lying(fall);
  while (sim.time() < request_time + plan.watch) {
    const bool row = episode.tick();
    if (episode.diverged()) break;  // put back on its feet by the reset, not by the policy: not stood up
    const double t = sim.time();
    if (!r.pushed && episode.policy().state() == StateId::Skill &&
        std::string(episode.policy().skill_phase()) == "flight") {
      Push p;
      p.body_frame = true;
      p.start = t + rng.uniform(plan.push_delay[0], plan.push_delay[1]);
      p.duration = plan.duration;
      p.torque[flip.axis] = -flip.direction * rng.uniform(plan.counter_torque[0], plan.counter_torque[1]);
      p.force[1] = (rng.uniform() < 0.5 ? -1.0 : 1.0) * rng.uniform(plan.side_force[0], plan.side_force[1]);
      sim.push(p);
      r.pushed = true;
    }
    if (row && episode.last_row().reset_triggered) {
      if (!r.triggered && r.pushed) r.report = episode.policy().skill_report().text;
      r.triggered = r.pushed;
      if (sim.truth().h > h_walk) ++r.triggers_in_air;
    }
    if (lying.update(is_lying(sim, fall), t) && r.pushed && !r.fell) {
      r.fell = true;
      fell_at = lying.since;
    }
    if (r.fell && r.triggered && is_back_on_feet(episode, fall)) {
      r.stood = t - fell_at <= fall.stand_within;
      break;
    }
    if (r.fell && t - fell_at > fall.stand_within) break;
  }
  return r;
}

}  // namespace set
