// Off-screen rendering cost of the robot scene (OSMesa/llvmpipe, one thread as in serve) and
// JPEG encoding, per frame. Run: build/bin/bench_render --benchmark_repetitions=3
// Arguments: width, height, offsamples, shadowsize (scene.xml's own: offsamples 0, shadowsize 1024),
// reflections (serve's default: off), shadows (serve's default: on).
#include <benchmark/benchmark.h>

#include "common/paths.h"
#include "engine/live/render/renderer.h"
#include "engine/robot/sim.h"

namespace {

struct Scene {
  set::Sim sim{set::load_engine_config(set::project_root())};
  Scene() { sim.reset(1); }
};

void BM_RenderFrame(benchmark::State& state) {
  Scene scene;
  set::render::RenderOptions o;
  o.width = static_cast<int>(state.range(0));
  o.height = static_cast<int>(state.range(1));
  o.offsamples = static_cast<int>(state.range(2));
  o.shadowsize = static_cast<int>(state.range(3));
  o.reflections = state.range(4) != 0;
  o.shadows = state.range(5) != 0;
  set::render::Renderer r(scene.sim.model(), scene.sim.index().trunk_body, o);
  r.render(scene.sim.data()->qpos, "track", "t 0.00 s");  // warm-up: shader compilation
  for (auto _ : state) {
    r.render(scene.sim.data()->qpos, "track", "t 0.00 s");
    benchmark::DoNotOptimize(r.rgb().data());
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrame)
    ->Args({640, 480, 0, 1024, 0, 1})  // serve's default
    ->Args({640, 480, 0, 1024, 1, 1})  // + reflections
    ->Args({640, 480, 0, 512, 0, 1})   // smaller shadow map
    ->Args({640, 480, 0, 1024, 0, 0})  // no shadows
    ->Args({640, 480, 4, 4096, 1, 1})  // MuJoCo's defaults
    ->Args({1280, 720, 0, 1024, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_EncodeJpeg(benchmark::State& state) {
  Scene scene;
  set::render::Renderer r(scene.sim.model(), scene.sim.index().trunk_body, {});
  r.render(scene.sim.data()->qpos, "track");
  size_t bytes = 0;
  for (auto _ : state) bytes = r.encode_jpeg(static_cast<int>(state.range(0))).size();
  state.counters["jpeg_kB"] = static_cast<double>(bytes) / 1024.0;
}
BENCHMARK(BM_EncodeJpeg)->Arg(80)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
