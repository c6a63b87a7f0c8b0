#include "engine/lab/evaluation/trials.h"

#include <cmath>

#include "common/random.h"
#include "engine/lab/evaluation/locomotion_suite_config.h"
#include "engine/lab/evaluation/tracking_meter.h"

namespace set {

TrialSetup load_trial_setup(const std::filesystem::path& root, const std::string& estimator) {
  TrialSetup setup;
  setup.engine = load_engine_config(root);
  setup.policy = policy_config_for(setup.engine);
  setup.estimator = estimator;
  return setup;
}

namespace {

// The trial's episode, its estimator driving, reset to the trial's seed.
std::unique_ptr<Episode> start_episode(const TrialSetup& setup, uint64_t seed) {
  auto episode = std::make_unique<Episode>(setup.engine, setup.policy);
  episode->add_builtin_estimator(setup.estimator);
  episode->set_driver(0);
  episode->reset(seed);
  return episode;
}

// A trial that draws values of its own: the fall rule, the episode reset to the seed, and the
// trial's draws (derive_seed(purpose, seed, 0)).
struct DrawingTrial {
  const FallRule& fall;
  std::unique_ptr<Episode> episode;
  Rng rng;
};

DrawingTrial start_drawing_trial(const TrialSetup& setup, uint64_t seed, const char* purpose) {
  return {trial_rules(setup.engine.root).fall, start_episode(setup, seed), Rng(derive_seed(purpose, seed, 0))};
}

// A fall fails the trial, and so does a blown-up sim.
bool fell_or_diverged(const Episode& episode, const FallRule& fall) {
  return has_fallen(episode.sim(), fall) || episode.diverged();
}

}  // namespace

bool has_fallen(const Sim& sim, const FallRule& rule) {
  const double* R = sim.data()->xmat + 9 * sim.index().trunk_body;
  return sim.truth().h < rule.min_height || R[8] < rule.min_upright;
}

bool has_fallen_outside_skill(const Episode& episode, const FallRule& rule) {
  return episode.policy().state() != StateId::Skill && has_fallen(episode.sim(), rule);
}

bool is_lying(const Sim& sim, const FallRule& rule) {
  return has_fallen(sim, rule) && sim.truth().h < rule.lying_height;
}

bool is_back_on_feet(const Episode& episode, const FallRule& rule) {
  return episode.policy().state() == StateId::Locomotion && !has_fallen(episode.sim(), rule) &&
         episode.sim().truth().h > rule.lying_height;
}

TrackingResult run_tracking_trial(const TrialSetup& setup, const Command& command, uint64_t seed) {
  const auto& tracking = locomotion_suite_config(setup.engine.root).tracking;
  const FallRule& fall = trial_rules(setup.engine.root).fall;
  auto episode = start_episode(setup, seed);
  episode->set_command(command);
  TrackingMeter meter(stride_ticks(setup.policy.locomotion, setup.engine.sim.estimator_hz));
  TrackingResult result;
  while (episode->sim().time() < tracking.seconds) {
    if (episode->tick()) meter.add(episode->sim(), episode->command(), episode->sim().time() >= tracking.settle);
    if (fell_or_diverged(*episode, fall)) {
      result.fell = true;
      break;
    }
  }
  meter.report(result);
  return result;
}

EpisodeResult run_random_episode(const TrialSetup& setup, uint64_t seed) {
  const auto& plan = locomotion_suite_config(setup.engine.root).episodes;
  auto [fall, episode, rng] = start_drawing_trial(setup, seed, "random-commands");
  const auto& range = setup.policy.command_range;
  TrackingMeter meter(stride_ticks(setup.policy.locomotion, setup.engine.sim.estimator_hz));
  EpisodeResult result;
  double next_change = 0, changed_at = 0;
  const double h_walk = setup.policy.stand.h_walk;
  while (episode->sim().time() < plan.seconds) {
    double t = episode->sim().time();
    if (t >= next_change) {
      Command c;
      c.vx = rng.uniform(range.vx_lo, range.vx_hi);
      c.vy = rng.uniform(-range.vy, range.vy);
      c.yaw_rate = rng.uniform(-range.yaw_rate, range.yaw_rate);
      episode->set_command(c);
      changed_at = t;
      next_change = t + rng.uniform(plan.hold_seconds[0], plan.hold_seconds[1]);
      meter.restart();
    }
    if (episode->tick()) {
      meter.add(episode->sim(), episode->command(), t - changed_at >= plan.settle);
      if (episode->last_row().reset_triggered) {
        ++result.reset_triggers;
        if (episode->last_row().truth.h > h_walk) ++result.false_resets;
      }
    }
    if (fell_or_diverged(*episode, fall)) {
      result.fell = true;
      break;
    }
  }
  meter.report(result);
  return result;
}

PushResult run_push_trial(const TrialSetup& setup, const std::array<double, 3>& dv, uint64_t seed) {
  const auto& plan = locomotion_suite_config(setup.engine.root).pushes;
  auto [fall, episode, rng] = start_drawing_trial(setup, seed, "push-trial");
  Command c;
  c.vx = rng.uniform(plan.vx[0], plan.vx[1]);
  c.vy = rng.uniform(plan.vy[0], plan.vy[1]);
  c.yaw_rate = rng.uniform(plan.yaw_rate[0], plan.yaw_rate[1]);
  episode->set_command(c);
  const double push_time = rng.uniform(plan.at[0], plan.at[1]);
  episode->sim().push(push_for_velocity_change(dv, episode->sim().total_mass(), push_time, plan.duration));
  while (episode->sim().time() < push_time + plan.survive) {
    episode->tick();
    if (fell_or_diverged(*episode, fall)) return {false};
  }
  return {true};
}

RecoveryResult run_fall_recovery_trial(const TrialSetup& setup, uint64_t seed) {
  const auto& plan = locomotion_suite_config(setup.engine.root).falls;
  auto [fall, episode, rng] = start_drawing_trial(setup, seed, "fall-trial");
  Command c;
  c.vx = rng.uniform(plan.vx[0], plan.vx[1]);
  episode->set_command(c);
  // A strong sideways shove plus a roll torque knocks the robot onto its side or back.
  const double push_time = rng.uniform(plan.at[0], plan.at[1]);
  double side = rng.uniform() < 0.5 ? -1.0 : 1.0;
  Push p = push_for_velocity_change({0, side * rng.uniform(plan.dv[0], plan.dv[1]), 0}, episode->sim().total_mass(),
                                    push_time, plan.duration);
  p.torque = {side * -rng.uniform(plan.roll_torque[0], plan.roll_torque[1]), 0, 0};
  episode->sim().push(p);
  RecoveryResult result;
  double fell_at = 0;
  LyingClock lying(fall);
  while (episode->sim().time() < push_time + plan.watch) {
    bool row = episode->tick();
    if (episode->diverged()) break;  // put back on its feet by the reset, not by the policy: not stood up
    double t = episode->sim().time();
    // A fall is lying on the ground (FallRule): a barrel roll that lands on the feet is not one.
    if (lying.update(is_lying(episode->sim(), fall), t) && !result.fell) {
      result.fell = true;
      fell_at = lying.since;
    }
    if (row && episode->last_row().reset_triggered) result.triggered = true;
    if (result.fell && result.triggered && is_back_on_feet(*episode, fall)) {
      result.time_to_stand = t - fell_at;
      result.stood = result.time_to_stand <= fall.stand_within;
      break;
    }
    if (result.fell && t - fell_at > fall.stand_within) break;
  }
  return result;
}

}  // namespace set
