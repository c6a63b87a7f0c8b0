// Steps per second of our full loop (physics + actuator model + sensors + observation) beside
// bare mj_step on the same model, in one run. Run: build/bin/bench_sim --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "common/paths.h"
#include "engine/robot/sim.h"
#include "tests/bench/bare_mj_step.h"

namespace {

set::EngineConfig config() { return set::load_engine_config(set::project_root()); }

set::JointTargets stand(const set::RobotConfig& robot) {
  set::JointTargets t;
  t.q = set::stand_joint_pose(robot);
  for (int k = 0; k < set::kNumJoints; ++k) {
    t.kp[k] = robot.default_kp[k % 3];
    t.kd[k] = robot.default_kd[k % 3];
  }
  return t;
}

// Bare mj_step on the same model from the same stand pose, with a plain joint PD written to ctrl
// so that the robot stands (same contacts) as in the full loop.
void BM_BareMjStep(benchmark::State& state) {
  set::Sim sim(config());
  sim.reset(1);
  const auto targets = stand(sim.config().robot);
  set::bench::bare_mj_step(state, sim, targets.q, targets.kp, targets.kd, 10);
}
BENCHMARK(BM_BareMjStep)->Unit(benchmark::kMicrosecond);

// Our loop per physics step: PD + limits, mj_step2/mj_step1, IMU sample; o every policy tick.
void BM_FullLoop(benchmark::State& state) {
  set::Sim sim(config());
  sim.reset(1);
  auto targets = stand(sim.config().robot);
  const int physics_per_policy = sim.config().sim.physics_per_policy();
  int ticks = 0;
  for (auto _ : state) {
    sim.step(targets);
    benchmark::DoNotOptimize(sim.observe());
    if (++ticks % sim.config().sim.policy_per_estimator() == 0) {
      benchmark::DoNotOptimize(sim.truth());
      sim.clear_imu();
    }
    if (sim.time() > 10) sim.reset(1);
  }
  state.counters["physics_steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * physics_per_policy, benchmark::Counter::kIsRate);
  state.counters["realtime_factor"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * physics_per_policy / sim.config().sim.physics_hz,
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FullLoop)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
