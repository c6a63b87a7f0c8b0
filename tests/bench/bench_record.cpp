// `record`'s speed (× real time) with the overlay drawn on the CPU against the old GL overlay, in
// one run: repetitions alternate the two (and a run without any overlay, the scene-only floor),
// the medians and their ratio are printed.
//   build/bin/bench_record [--scenario walk] [--size 640x480] [--fps 30] [--repetitions 3]
// Old ("gl overlay"): MuJoCo's mjr_figure / mjr_overlay drawn in the renderer's GL context over the
// rendered frame, read back once, into an off-screen buffer of the model's 1920 x 1080. Now ("cpu
// overlay"): the scene rendered into a buffer of the frame's size and read back, the overlay drawn
// into the RGB frame with Cairo on the writer thread. All at 16 x 8 tessellation.
// First, where the GL thread's time goes: one renderer, one pose, per frame. (In the record runs the
// gl overlay's "render" is only the submission: llvmpipe rasterizes the scene when the overlay's read
// back asks for it, so that time shows up as overlay.)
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
#include "engine/live/video/overlay.h"
#include "engine/live/video/recorder.h"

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
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_record: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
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

  enum Variant { kGlOverlay, kCpuOverlay, kNoOverlay };
  const char* variant_names[] = {"gl overlay", "cpu overlay", "no overlay"};
  auto run = [&](Variant variant) {
    set::video::RecordOptions o;
    o.root = set::project_root();
    o.scenario = scenario;
    o.out = out;
    o.fps = fps;
    std::tie(o.width, o.height) = set::video::parse_size(size);
    o.gl_overlay = variant == kGlOverlay;
    o.exact_render_buffer = variant != kGlOverlay;
    o.overlay = variant != kNoOverlay;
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
    set::render::RenderOptions ro;
    ro.width = w, ro.height = h, ro.shadows = false, ro.numslices = 16, ro.numstacks = 8;
    set::render::Renderer renderer(sim.model(), sim.index().trunk_body, ro);
    set::video::OverlayPainter gl_painter(sim.model(), w, h);
    set::video::CpuOverlayPainter cpu_painter(w, h);
    set::video::PlotHistory plots;
    for (int i = 0; i <= 200; ++i) {
      const set::Privileged truth{0.25 + 0.03 * std::sin(i * 0.1), 1.0 + 0.2 * std::cos(i * 0.07), 0, 0};
      plots.add(i * 0.02, truth, {truth.h + 0.01, truth.vx - 0.1, 0, 0});
    }
    set::video::PanelOverlay overlay;
    overlay.estimator = "set:walk", overlay.time = 4.0, overlay.state = "locomotion", overlay.command.vx = 1.0;
    std::vector<unsigned char> frame;
    const char* names[] = {"scene render + read back", "scene + gl overlay + read back",
                           "scene + read back + cpu overlay", "  of which the cpu overlay alone"};
    std::vector<std::vector<double>> ms(std::size(names));
    renderer.render(sim.data()->qpos, "track");  // the painter checks once that it can paint in place
    if (!gl_painter.paint(renderer.rgb(), overlay, plots, frame)) {
      std::fprintf(stderr, "bench_record: the gl overlay cannot paint in place here\n");
      return 1;
    }
    for (int k = 0; k < repetitions; ++k) {
      auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < 60; ++i) renderer.render(sim.data()->qpos, "track");
      ms[0].push_back(ms_since(t0) / 60);
      t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < 60; ++i) {
        renderer.render(sim.data()->qpos, "track", "", false);
        gl_painter.paint(renderer.rgb(), overlay, plots, frame);
      }
      ms[1].push_back(ms_since(t0) / 60);
      double cpu = 0;
      t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < 60; ++i) {
        renderer.render(sim.data()->qpos, "track");
        frame = renderer.rgb();
        auto t1 = std::chrono::steady_clock::now();
        cpu_painter.paint(frame, overlay, plots);
        cpu += ms_since(t1);
      }
      ms[2].push_back(ms_since(t0) / 60);
      ms[3].push_back(cpu / 60);
    }
    for (size_t v = 0; v < std::size(names); ++v)
      std::printf("per frame, %-33s %5.1f ms (median)\n", names[v], median(ms[v]));
  }
  std::vector<std::vector<double>> speed(3), gl_ms(3), overlay_ms(3);
  std::vector<double> ratios;
  try {
    for (int k = 0; k < repetitions; ++k) {
      std::printf("repetition %d\n", k + 1);
      Run runs[3];
      for (Variant v : {kGlOverlay, kCpuOverlay, kNoOverlay}) {
        runs[v] = run(v);
        speed[v].push_back(runs[v].speed);
        gl_ms[v].push_back(runs[v].render_ms + (v == kGlOverlay ? runs[v].overlay_ms : 0));
        overlay_ms[v].push_back(runs[v].overlay_ms);
      }
      ratios.push_back(runs[kCpuOverlay].speed / runs[kGlOverlay].speed);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_record: %s\n", e.what());
    fs::remove(out);
    return 1;
  }
  fs::remove(out);
  std::printf(
      "median speed: gl overlay (old) %.2fx, cpu overlay (now) %.2fx, no overlay %.2fx real time; ratio now/old "
      "%.2f (median of per-repetition ratios %.2f)\n",
      median(speed[kGlOverlay]), median(speed[kCpuOverlay]), median(speed[kNoOverlay]),
      median(speed[kCpuOverlay]) / median(speed[kGlOverlay]), median(ratios));
  std::printf(
      "median GL-thread time per frame: gl overlay %.1f ms (of which overlay %.1f), cpu overlay %.1f ms (overlay "
      "%.1f ms on the writer thread), no overlay %.1f ms\n",
      median(gl_ms[kGlOverlay]), median(overlay_ms[kGlOverlay]), median(gl_ms[kCpuOverlay]),
      median(overlay_ms[kCpuOverlay]), median(gl_ms[kNoOverlay]));
  return 0;
}
