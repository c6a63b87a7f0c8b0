#include "engine/lab/evaluation/trials.h"

#include <atomic>
#include <cmath>
#include <deque>
#include <thread>

#include "common/random.h"
#include "engine/lab/evaluation/tracking_meter.h"

namespace set {

namespace {

std::unique_ptr<Episode> make_episode(const TrialSetup& setup) {
  auto episode = std::make_unique<Episode>(setup.engine, setup.policy);
  episode->add_builtin_estimator(setup.estimator);
  episode->set_driver(0);
  return episode;
}

int stride_window(const TrialSetup& setup) {
  return std::max(1, static_cast<int>(std::lround(setup.policy.locomotion.gait_period * setup.engine.sim.estimator_hz)));
}

}  // namespace

bool has_fallen(const Sim& sim) {
  const double* R = sim.data()->xmat + 9 * sim.index().trunk_body;
  return sim.truth().h < 0.12 || R[8] < 0.5;
}

bool has_fallen_outside_skill(const Episode& episode) {
  return episode.policy().state() != StateId::Skill && has_fallen(episode.sim());
}

bool is_lying(const Sim& sim) { return has_fallen(sim) && sim.truth().h < 0.2; }

bool is_back_on_feet(const Episode& episode) {
  return episode.policy().state() == StateId::Locomotion && !has_fallen(episode.sim()) && episode.sim().truth().h > 0.2;
}

TrackingResult run_tracking_trial(const TrialSetup& setup, const Command& command, uint64_t seed, double seconds) {
  auto episode = make_episode(setup);
  episode->reset(seed);
  episode->set_command(command);
  TrackingMeter meter(stride_window(setup));
  TrackingResult result;
  while (episode->sim().time() < seconds) {
    if (episode->tick()) meter.add(episode->sim(), episode->command(), episode->sim().time() >= 1.0);
    if (has_fallen(episode->sim())) {
      result.fell = true;
      break;
    }
  }
  meter.report(result);
  return result;
}

EpisodeResult run_random_episode(const TrialSetup& setup, uint64_t seed, double seconds) {
  auto episode = make_episode(setup);
  episode->reset(seed);
  Rng rng(derive_seed("random-commands", seed, 0));
  const auto& range = setup.policy.command_range;
  TrackingMeter meter(stride_window(setup));
  EpisodeResult result;
  double next_change = 0, changed_at = 0;
  const double h_walk = setup.policy.stand.h_walk;
  while (episode->sim().time() < seconds) {
    double t = episode->sim().time();
    if (t >= next_change) {
      Command c;
      c.vx = rng.uniform(range.vx_lo, range.vx_hi);
      c.vy = rng.uniform(-range.vy, range.vy);
      c.yaw_rate = rng.uniform(-range.yaw_rate, range.yaw_rate);
      episode->set_command(c);
      changed_at = t;
      next_change = t + rng.uniform(2.0, 5.0);
      meter.restart();
    }
    if (episode->tick()) {
      meter.add(episode->sim(), episode->command(), t - changed_at >= 1.0);
      if (episode->last_row().reset_triggered) {
        ++result.reset_triggers;
        if (episode->last_row().truth.h > h_walk) ++result.false_resets;
      }
    }
    if (has_fallen(episode->sim())) {
      result.fell = true;
      break;
    }
  }
  meter.report(result);
  return result;
}

PushResult run_push_trial(const TrialSetup& setup, const std::array<double, 3>& dv, uint64_t seed) {
  auto episode = make_episode(setup);
  episode->reset(seed);
  Rng rng(derive_seed("push-trial", seed, 0));
  Command c;
  c.vx = rng.uniform(-0.5, 1.0);
  c.vy = rng.uniform(-0.2, 0.2);
  c.yaw_rate = rng.uniform(-0.5, 0.5);
  episode->set_command(c);
  const double push_time = rng.uniform(2.0, 3.0);
  episode->sim().push(push_for_velocity_change(dv, episode->sim().total_mass(), push_time, 0.1));
  while (episode->sim().time() < push_time + 3.0) {
    episode->tick();
    if (has_fallen(episode->sim())) return {false};
  }
  return {true};
}

RecoveryResult run_fall_recovery_trial(const TrialSetup& setup, uint64_t seed) {
  auto episode = make_episode(setup);
  episode->reset(seed);
  Rng rng(derive_seed("fall-trial", seed, 0));
  Command c;
  c.vx = rng.uniform(0.0, 1.0);
  episode->set_command(c);
  // A strong sideways shove plus a roll torque knocks the robot onto its side or back.
  const double push_time = rng.uniform(1.5, 2.5);
  double side = rng.uniform() < 0.5 ? -1.0 : 1.0;
  Push p = push_for_velocity_change({0, side * rng.uniform(2.0, 2.5), 0}, episode->sim().total_mass(), push_time, 0.15);
  p.torque = {side * -rng.uniform(15.0, 25.0), 0, 0};
  episode->sim().push(p);
  RecoveryResult result;
  double fell_at = 0;
  LyingClock lying;
  while (episode->sim().time() < push_time + 12.0) {
    bool row = episode->tick();
    double t = episode->sim().time();
    // A fall is lying on the ground for 0.3 s: a barrel roll that lands on the feet is not one.
    if (lying.update(is_lying(episode->sim()), t) && !result.fell) {
      result.fell = true;
      fell_at = lying.since;
    }
    if (row && episode->last_row().reset_triggered) result.triggered = true;
    if (result.fell && result.triggered && is_back_on_feet(*episode)) {
      result.time_to_stand = t - fell_at;
      result.stood = result.time_to_stand <= 8.0;
      break;
    }
    if (result.fell && t - fell_at > 8.0) break;
  }
  return result;
}

}  // namespace set
