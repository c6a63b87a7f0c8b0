// `record`'s speed (× real time) with its overlay (drawn on the CPU into the read-back frame,
// engine/live/video/cpu_overlay.h) against the scene-only floor (no overlay), in one run:
// repetitions alternate the two, the medians and their ratio are printed.
//   build/bin/bench_record [--scenario walk] [--size 640x480] [--fps 30] [--repetitions 3]
// First, where a frame's time goes: one renderer, one pose, per frame.
// LP_NUM_THREADS as `record` sets it (2) unless given.
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "common/paths.h"
#include "engine/live/render/renderer.h"
#include "engine/robot/sim.h"
#include "engine/live/video/cpu_overlay.h"
#include "engine/live/video/recorder.h"
#include "engine/live/video/video_render.h"
#include "tests/bench/bench_flags.h"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n == 0 ? 0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Run {
  double speed, render_ms, overlay_ms;
};

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario = "walk", size = "640x480";
  int fps = 30, repetitions = 3;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&] { return set::bench::flag_value(argc, argv, i, "bench_record: "); };
    if (a == "--scenario")
      scenario = value();
    else if (a == "--size")
      size = value();
    else if (a == "--fps")
      fps = std::atoi(value().c_str());
    else if (a == "--repetitions")
      repetitions = std::atoi(value().c_str());
    else if (a == "--help" || a == "-h") {
      std::printf("bench_record [--scenario NAME|FILE] [--size WxH] [--fps N] [--repetitions N]\n");
      return 0;
    } else {
      std::fprintf(stderr, "bench_record: unknown argument %s (see --help)\n", a.c_str());
      return 2;
    }
  }
  if (repetitions < 1 || fps < 1) {
    std::fprintf(stderr, "bench_record: --repetitions and --fps must be >= 1\n");
    return 2;
  }
  setenv("LP_NUM_THREADS", "2", 0);  // as `record` does
  namespace fs = std::filesystem;
  fs::path out = fs::temp_directory_path() / ("bench-record-" + std::to_string(getpid()) + ".mp4");

  enum Variant { kOverlay, kNoOverlay };
  const char* variant_names[] = {"overlay", "no overlay"};
  auto run = [&](Variant variant) {
    set::video::RecordOptions o;
    o.root = set::project_root();
    o.scenario = scenario;
    o.out = out;
    o.fps = fps;
    std::tie(o.width, o.height) = set::video::parse_size(size);
    o.overlay = variant == kOverlay;
    Run r{};
    set::video::RecordResult result = set::video::record_scenario(o);
    r.speed = result.speed;
    r.render_ms = result.render_ms;
    r.overlay_ms = result.compose_ms;
    std::printf(
        "  %-11s %.2fx real time (%.1f s of video in %.1f s; per frame render %.1f ms, overlay %.1f ms, "
        "sim %.1f ms, to ffmpeg %.1f ms)\n",
        variant_names[variant], result.speed, result.duration, result.wall_seconds, result.render_ms, result.compose_ms,
        result.sim_ms, result.encode_wait_ms);
    std::fflush(stdout);
    return r;
  };

  std::printf("bench_record: scenario %s, %s at %d fps, %d repetitions, LP_NUM_THREADS=%s\n", scenario.c_str(),
              size.c_str(), fps, repetitions, getenv("LP_NUM_THREADS"));
  // Where the GL thread's time goes: one renderer with record's settings, one pose, 60 frames per
  // variant (alternating; median of the repetitions' means), the overlay over a 4 s plot history.
  {
    set::Sim sim(set::load_engine_config(set::project_root()));
    sim.reset(1);
    auto [w, h] = set::video::parse_size(size);
    const set::render::RenderOptions ro = set::video::video_render_options(w, h, false);
    set::render::Renderer renderer(sim.model(), sim.index().trunk_body, ro);
    set::video::CpuOverlayPainter cpu_painter(w, h);
    set::video::PlotHistory plots;
    for (int i = 0; i <= 200; ++i) {
      const set::Privileged truth{0.25 + 0.03 * std::sin(i * 0.1), 1.0 + 0.2 * std::cos(i * 0.07), 0, 0};
      plots.add(i * 0.02, truth, {truth.h + 0.01, truth.vx - 0.1, 0, 0});
    }
    set::video::PanelOverlay overlay;
    overlay.estimator = "set:walk", overlay.time = 4.0, overlay.state = "locomotion", overlay.command.vx = 1.0;
    std::vector<unsigned char> frame;
    const char* names[] = {"scene render + read back", "scene + read back + overlay", "  of which the overlay alone"};
    std::vector<std::vector<double>> ms(std::size(names));
    renderer.render(sim.data()->qpos, "track");
    for (int k = 0; k < repetitions; ++k) {
      auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < 60; ++i) renderer.render(sim.data()->qpos, "track");
      ms[0].push_back(ms_since(t0) / 60);
      double cpu = 0;
      t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < 60; ++i) {
        renderer.render(sim.data()->qpos, "track");
        frame = renderer.rgb();
        auto t1 = std::chrono::steady_clock::now();
        cpu_painter.paint(frame, overlay, plots);
        cpu += ms_since(t1);
      }
      ms[1].push_back(ms_since(t0) / 60);
      ms[2].push_back(cpu / 60);
    }
    for (size_t v = 0; v < std::size(names); ++v)
      std::printf("per frame, %-33s %5.1f ms (median)\n", names[v], median(ms[v]));
  }
  std::vector<std::vector<double>> speed(2), render_ms(2), overlay_ms(2);
  std::vector<double> ratios;
  try {
    for (int k = 0; k < repetitions; ++k) {
      std::printf("repetition %d\n", k + 1);
      Run runs[2];
      for (Variant v : {kOverlay, kNoOverlay}) {
        runs[v] = run(v);
        speed[v].push_back(runs[v].speed);
        render_ms[v].push_back(runs[v].render_ms);
        overlay_ms[v].push_back(runs[v].overlay_ms);
      }
      ratios.push_back(runs[kOverlay].speed / runs[kNoOverlay].speed);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_record: %s\n", e.what());
    fs::remove(out);
    return 1;
  }
  fs::remove(out);
  std::printf(
      "median speed: overlay %.2fx, no overlay %.2fx real time; ratio %.2f (median of per-repetition ratios %.2f)\n",
      median(speed[kOverlay]), median(speed[kNoOverlay]), median(speed[kOverlay]) / median(speed[kNoOverlay]),
      median(ratios));
  std::printf("median per frame: render %.1f ms, overlay %.1f ms on the writer thread (no overlay: render %.1f ms)\n",
              median(render_ms[kOverlay]), median(overlay_ms[kOverlay]), median(render_ms[kNoOverlay]));
  return 0;
}
