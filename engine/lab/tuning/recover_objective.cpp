#include "engine/lab/tuning/recover_objective.h"

#include <algorithm>

#include "common/random.h"

namespace set {

RecoverTrial recover_trial(const TrialSetup& setup, const RecoverConfig& config, InitialPose pose, uint64_t seed,
                           double time_limit) {
  PolicyConfig policy = setup.policy;
  policy.recover = config;
  Episode episode(setup.engine, policy);
  episode.add_builtin_estimator(setup.estimator);
  episode.reset(seed, pose, StateId::Recover);
  RecoverTrial trial;
  const Sim& sim = episode.sim();
  const FallRule& fall = trial_rules(setup.engine.root).fall;  // once, not every tick
  while (sim.time() < time_limit) {
    episode.tick();
    if (episode.diverged()) break;  // put back on its feet by the reset, not by the policy
    trial.best_upright = std::max(trial.best_upright, sim.data()->xmat[9 * sim.index().trunk_body + 8]);
    if (is_back_on_feet(episode, fall)) {
      trial.time_to_stand = sim.time();
      break;
    }
  }
  return trial;
}

RecoverScore score_recover(const TrialSetup& setup, const RecoverConfig& config, int trials, uint64_t seed,
                           double time_limit, bool falls_only) {
  RecoverScore s;
  int successes = 0;
  double time_sum = 0;
  TrialSetup with_config = setup;
  with_config.policy.recover = config;
  for (int i = 0; i < trials; ++i) {
    RecoverTrial trial;
    uint64_t trial_seed = derive_seed("tune-recover", seed, i);
    if (falls_only || i % 3 == 2) {  // a real fall from a strong push: legs and body in whatever state it leaves
      RecoveryResult fall = run_fall_recovery_trial(with_config, trial_seed);
      if (!fall.fell) continue;
      trial.best_upright = fall.stood ? 1.0 : 0.0;
      trial.time_to_stand = fall.stood ? fall.time_to_stand : -1.0;
    } else {
      InitialPose pose = i % 3 ? InitialPose::Back : InitialPose::Side;
      trial = recover_trial(setup, config, pose, trial_seed, time_limit);
    }
    s.mean_best_upright += trial.best_upright / trials;
    if (trial.time_to_stand >= 0) {
      ++successes;
      time_sum += trial.time_to_stand;
    }
  }
  s.success_rate = trials ? static_cast<double>(successes) / trials : 0;
  s.mean_time = successes ? time_sum / successes : time_limit;
  s.score = s.success_rate - 0.1 * s.mean_time + 0.3 * s.mean_best_upright;
  return s;
}

}  // namespace set
