#include "engine/evaluation/skill_trials.h"

#include <cmath>

#include "common/random.h"

namespace set {

double trunk_yaw(const Sim& sim) {
  const double* R = sim.data()->xmat + 9 * sim.index().trunk_body;
  return std::atan2(R[3], R[0]);
}

double wrap_angle(double a) { return std::remainder(a, 2 * M_PI); }

bool skill_succeeded(Skill skill, bool in_locomotion, double rotation, double heading_change) {
  const bool rotated = skill == Skill::Jump || std::abs(rotation - 2 * M_PI) <= M_PI / 6;
  return in_locomotion && rotated && std::abs(heading_change) <= 20.0 * M_PI / 180.0;
}

SkillTrialResult run_skill_trial(const TrialSetup& setup, Skill skill, uint64_t seed) {
  Episode episode(setup.engine, setup.policy);
  episode.add_builtin_estimator(setup.estimator);
  episode.reset(seed);
  Rng rng(derive_seed("skill-trial", seed, 0));
  SkillTrialResult r;
  Command c;
  c.vx = r.speed = rng.uniform(0.5, 1.5);
  const auto range = episode.policy().height_range(skill);
  c.jump_height = r.target = rng.uniform(range[0], range[1]);
  episode.set_command(c);
  const double request_time = rng.uniform(2.5, 4.0);
  const Sim& sim = episode.sim();
  while (sim.time() < request_time) {
    episode.tick();
    if (has_fallen(sim)) return r;
  }
  const double yaw_before = trunk_yaw(sim);
  r.accepted = episode.request_skill(skill).empty();
  if (!r.accepted) return r;
  double landed_at = -1, last_pitch = 0, last_roll = 0;
  bool started = false;
  while (sim.time() < request_time + 6.0) {
    bool row = episode.tick();
    if (row && episode.last_row().reset_triggered) ++r.reset_triggers;
    const double* R = sim.data()->xmat + 9 * sim.index().trunk_body;
    double pitch = std::atan2(-R[6], R[8]), roll = std::atan2(R[7], R[8]);
    if (episode.policy().state() == StateId::Skill) {
      started = true;
      r.rotation += std::abs(wrap_angle(pitch - last_pitch)) * (skill == Skill::Backflip) +
                    std::abs(wrap_angle(roll - last_roll)) * (skill == Skill::Sideflip);
      if (landed_at < 0) r.apex = std::max(r.apex, sim.truth().h);
    }
    last_pitch = pitch;
    last_roll = roll;
    if (started && landed_at < 0 && episode.policy().state() != StateId::Skill) landed_at = sim.time();
    if (started && landed_at < 0 && std::string(episode.policy().skill_phase()) == "land") landed_at = sim.time();
    if (has_fallen(sim)) return r;
    if (landed_at >= 0 && sim.time() >= landed_at + 2.0) break;
  }
  r.landed = landed_at >= 0;
  r.heading_change = std::abs(wrap_angle(trunk_yaw(sim) - yaw_before));
  r.success = r.landed &&
              skill_succeeded(skill, episode.policy().state() == StateId::Locomotion, r.rotation, r.heading_change);
  return r;
}

}  // namespace set
