// The torch kind's tick (a full window of 20 ticks, one thread) against the C++ SET's: the shipped
// set-all as C++ SET and as TorchScript (examples/pytorch/export_set.py), and the PyTorch example's
// GRU (tests/bench/torch_bench_gru.py); each with the heap allocations it makes per tick on the
// calling thread (malloc interposed: tests/estimator/malloc_counter.cpp).
// Run: build/bin/bench_torch_kind --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "common/paths.h"
#include "common/random.h"
#include "estimator/set/set_inference.h"
#include "estimator/torch/torch_estimator.h"
#include "tests/estimator/malloc_counter.h"

namespace {

namespace fs = std::filesystem;

const fs::path& modules() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("bench-torch-kind-" + std::to_string(::getpid()));
    fs::create_directories(d);
    const fs::path root = set::project_root();
    const std::string set_cmd = "/usr/bin/python3 " + (root / "examples/pytorch/export_set.py").string() + " " +
                                (root / "assets/weights/set-all.safetensors").string() + " " +
                                (d / "set-all.pt").string() + " > /dev/null";
    const std::string gru_cmd =
        "/usr/bin/python3 " + (root / "tests/bench/torch_bench_gru.py").string() + " " + (d / "gru.pt").string();
    if (std::system(set_cmd.c_str()) != 0 || std::system(gru_cmd.c_str()) != 0)
      throw std::runtime_error("writing the modules failed (needs Debian's python3-torch)");
    return d;
  }();
  return dir;
}

void tick(benchmark::State& state, set::Estimator& est) {
  set::Observation o;
  set::ImuExtension imu;
  set::Rng rng(3);
  for (double& v : o.values) v = rng.normal();
  for (int t = 0; t < 40; ++t) est.update(o, imu);  // a full window, warmed up
  size_t allocations = 0;
  int64_t ticks = 0;
  for (auto _ : state) {
    o.values[0] += 1e-3;
    set::test::MallocCounter counter;
    benchmark::DoNotOptimize(est.update(o, imu));
    allocations += counter.count();
    ++ticks;
  }
  state.counters["allocs_per_tick"] = static_cast<double>(allocations) / static_cast<double>(ticks);
}

void BM_CppSetTick(benchmark::State& state) {
  auto est = set::SetEstimator::load(set::project_root() / "assets/weights/set-all.safetensors", "set:all");
  tick(state, *est);
}
BENCHMARK(BM_CppSetTick)->Unit(benchmark::kMicrosecond);

void BM_TorchSetTick(benchmark::State& state) {
  auto est = set::TorchEstimator::load(modules() / "set-all.pt", "torch:set-all.pt");
  tick(state, *est);
}
BENCHMARK(BM_TorchSetTick)->Unit(benchmark::kMicrosecond);

void BM_TorchGruTick(benchmark::State& state) {
  auto est = set::TorchEstimator::load(modules() / "gru.pt", "torch:gru.pt");
  tick(state, *est);
}
BENCHMARK(BM_TorchGruTick)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
