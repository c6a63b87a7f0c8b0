// One SET inference tick (a full window of H = 20 steps, 39 tokens), 6 blocks, 4 heads, one thread.
// Run: build/bin/bench_set --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "common/random.h"
#include "estimator/set/set_inference.h"

namespace {

set::SetModelFile bench_model(int d) {
  set::SetModelFile m;
  m.config.d_model = d;
  m.config.heads = 4;
  m.config.blocks = 6;
  m.config.context = 20;
  m.params = set::init_set_params(m.config, 1);
  m.normalization.obs_mean.assign(set::kObsDim, 0.f);
  m.normalization.obs_std.assign(set::kObsDim, 1.f);
  m.normalization.priv_mean.assign(set::kPrivDim, 0.f);
  m.normalization.priv_std.assign(set::kPrivDim, 1.f);
  return m;
}

void BM_SetInferenceTick(benchmark::State& state) {
  set::SetEstimator est(bench_model(static_cast<int>(state.range(0))));
  set::Observation o;
  set::ImuExtension imu;
  set::Rng rng(3);
  for (double& v : o.values) v = rng.normal();
  for (int t = 0; t < 20; ++t) est.update(o, imu);  // fill the window: every tick below is full size
  for (auto _ : state) {
    o.values[0] += 1e-3;
    benchmark::DoNotOptimize(est.update(o, imu));
  }
  state.SetLabel("d=" + std::to_string(state.range(0)) + " H=20 blocks=6 heads=4");
}
BENCHMARK(BM_SetInferenceTick)->Arg(64)->Arg(128)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
