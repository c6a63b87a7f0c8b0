// The PPO walking run's costs on one core: WalkEnv steps per second (policy 50 Hz) with physics at
// 200 Hz and at 1 kHz, beside bare mj_step on the same model at the same timestep (the ratio of
// physics steps per second is the env's overhead: PD and limits, sensors, observation, rewards),
// and the PPO update's and the policy forward's cost per sample for a few network sizes.
// Run: build/bin/bench_rl_env --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "common/paths.h"
#include "common/random.h"
#include "engine/lab/rl/walk_env.h"
#include "engine/lab/training/walk_train_run.h"
#include "rl/ppo.h"
#include "tests/bench/bare_mj_step.h"

namespace {

const set::RlWalkConfig& shipped() {
  static const set::RlWalkConfig c = set::read_rl_walk_config(set::project_root() / "configs/training/rl_walk.json");
  return c;
}
const set::EngineConfig& engine() {
  static const set::EngineConfig e = set::load_engine_config(set::project_root());
  return e;
}

// One env step (one policy tick) with random actions of the initial policy's spread (std 1), resetting
// on falls and at the episode's end as the trainer does.
void BM_WalkEnvStep(benchmark::State& state) {
  set::WalkEnvConfig c = shipped().env;
  c.physics_hz = static_cast<int>(state.range(0));
  set::WalkEnv env(engine(), c);
  std::vector<float> obs(env.obs_dim()), action(env.act_dim());
  set::Rng rng(1);
  uint64_t episode = 0;
  env.reset(episode++, obs);
  long long resets = 0;
  for (auto _ : state) {
    for (float& a : action) a = static_cast<float>(rng.normal());
    const set::StepOutcome out = env.step(action, obs);
    if (out.done || out.truncated) {
      env.reset(episode++, obs);
      ++resets;
    }
  }
  const double per_policy = static_cast<double>(c.physics_hz) / c.policy_hz;
  state.counters["env_steps_per_s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
  state.counters["physics_steps_per_s"] =
      benchmark::Counter(state.iterations() * per_policy, benchmark::Counter::kIsRate);
  state.counters["resets"] = static_cast<double>(resets);
}
BENCHMARK(BM_WalkEnvStep)->Arg(200)->Arg(1000)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

// Bare mj_step on the env's model at the same timestep, a plain PD at the env's gains to the stand
// pose written to ctrl so the robot stands on its feet (contacts as in the env).
void BM_BareMjStep(benchmark::State& state) {
  set::EngineConfig e = engine();
  e.sim.physics_hz = static_cast<int>(state.range(0));
  e.sim.policy_hz = 50;
  set::Sim sim(e);
  sim.reset(1);
  set::bench::JointArray kp, kd;
  kp.fill(20.0);
  kd.fill(0.5);
  set::bench::bare_mj_step(state, sim, set::stand_joint_pose(e.robot), kp, kd, 20);
}
BENCHMARK(BM_BareMjStep)->Arg(200)->Arg(1000)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

std::vector<int> widths(int code) {
  switch (code) {
    case 0: return {128, 128};
    case 1: return {256, 128};
    default: return {512, 256, 128};
  }
}

// One PPO update (5 epochs x 4 minibatches, rsl_rl's defaults) on a rollout of the shipped size
// (128 envs x 24 steps) of random data; cost per sample of the rollout.
void BM_PpoUpdate(benchmark::State& state) {
  const set::PpoTrainerConfig& t = shipped().trainer;
  const int obs_dim = shipped().env.obs_dim(), act_dim = set::kNumJoints;
  set::ActorCriticConfig mc;
  mc.obs_dim = obs_dim;
  mc.act_dim = act_dim;
  mc.actor_hidden = mc.critic_hidden = widths(static_cast<int>(state.range(0)));
  set::ActorCritic model(mc, 1);
  set::Ppo ppo(t.ppo, model, 1);
  set::PpoRollout r(t.ppo.steps_per_env, t.num_envs, obs_dim, act_dim);
  set::Rng rng(2);
  for (float& x : r.obs) x = static_cast<float>(rng.normal());
  for (float& x : r.actions) x = static_cast<float>(rng.normal());
  std::vector<set::Rng> rngs;
  for (int e = 0; e < r.rows(); ++e) rngs.emplace_back(e);
  const auto& s = model.act(r.obs.data(), r.rows(), rngs.data());
  std::copy_n(s.mean.data(), r.means.size(), r.means.begin());
  std::copy_n(s.log_prob.data(), r.log_probs.size(), r.log_probs.begin());
  std::copy_n(s.value.data(), r.values.size(), r.values.begin());
  for (float& x : r.rewards) x = static_cast<float>(rng.uniform());
  std::copy_n(model.log_std(), act_dim, r.log_std.begin());
  const std::vector<float> params = model.params();
  for (auto _ : state) {
    state.PauseTiming();
    model.params() = params;  // every update from the same start
    state.ResumeTiming();
    benchmark::DoNotOptimize(ppo.update(r));
  }
  state.SetItemsProcessed(state.iterations() * r.rows());  // samples: 1e6 / items_per_second us each
  state.SetLabel(std::to_string(mc.actor_hidden[0]) + "-" + std::to_string(mc.actor_hidden[1]) +
                 (mc.actor_hidden.size() > 2 ? "-" + std::to_string(mc.actor_hidden[2]) : ""));
}
BENCHMARK(BM_PpoUpdate)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// The rollout's policy and value forward for the shipped batch (128 envs), per sample.
void BM_PolicyForward(benchmark::State& state) {
  const set::PpoTrainerConfig& t = shipped().trainer;
  set::ActorCriticConfig mc;
  mc.obs_dim = shipped().env.obs_dim();
  mc.act_dim = set::kNumJoints;
  mc.actor_hidden = mc.critic_hidden = widths(static_cast<int>(state.range(0)));
  set::ActorCritic model(mc, 1);
  std::vector<float> obs(static_cast<size_t>(t.num_envs) * mc.obs_dim, 0.1f);
  std::vector<set::Rng> rngs;
  for (int e = 0; e < t.num_envs; ++e) rngs.emplace_back(e);
  for (auto _ : state) benchmark::DoNotOptimize(model.act(obs.data(), t.num_envs, rngs.data()));
  state.SetItemsProcessed(state.iterations() * t.num_envs);
}
BENCHMARK(BM_PolicyForward)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
