// `record`'s speed (× real time) with the current render settings against the old ones, in one
// run: repetitions alternate the two, the medians and their ratio are printed, and the PSNR of one
// frame of each says what the faster settings cost in picture.
//   build/bin/bench_record [--scenario walk] [--size 640x480] [--fps 30] [--repetitions 3]
// Old ("baseline"): MuJoCo's tessellation (28 slices × 16 stacks) and two read-backs per frame with
// the overlay (the render, then the overlay). Now: 16 × 8 and one read-back after the overlay.
// LP_NUM_THREADS as `record` sets it (2) unless given.
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "common/paths.h"
#include "engine/render/renderer.h"
#include "engine/sim.h"
#include "engine/video/recorder.h"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n == 0 ? 0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double psnr(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
  if (a.size() != b.size() || a.empty()) return 0;
  double se = 0;
  for (size_t i = 0; i < a.size(); ++i) se += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
  double mse = se / a.size();
  return mse == 0 ? INFINITY : 10 * std::log10(255.0 * 255.0 / mse);
}

struct Run {
  double speed, render_ms, overlay_ms;
  std::vector<unsigned char> frame;
};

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
  const long tap = 3L * fps;  // a frame 3 s in, to compare pictures

  auto run = [&](bool baseline) {
    set::video::RecordOptions o;
    o.root = set::project_root();
    o.scenario = scenario;
    o.out = out;
    o.fps = fps;
    std::tie(o.width, o.height) = set::video::parse_size(size);
    if (baseline) {
      o.numslices = o.numstacks = -1;
      o.single_readback = false;
    }
    Run r{};
    o.frame_tap = [&](long index, const std::vector<unsigned char>& rgb) {
      if (index == tap) r.frame = rgb;
    };
    set::video::RecordResult result = set::video::record_scenario(o);
    r.speed = result.speed;
    r.render_ms = result.render_ms;
    r.overlay_ms = result.compose_ms;
    std::printf(
        "  %-8s %.2fx real time (%.1f s of video in %.1f s; per frame render %.1f ms, overlay %.1f ms, "
        "sim %.1f ms, to ffmpeg %.1f ms)\n",
        baseline ? "baseline" : "now", result.speed, result.duration, result.wall_seconds, result.render_ms,
        result.compose_ms, result.sim_ms, result.encode_wait_ms);
    std::fflush(stdout);
    return r;
  };

  std::printf("bench_record: scenario %s, %s at %d fps, %d repetitions, LP_NUM_THREADS=%s\n", scenario.c_str(),
              size.c_str(), fps, repetitions, getenv("LP_NUM_THREADS"));
  // Where the GL time goes: one renderer, the same pose, frames rendered and read back, per variant
  // (alternating, median of the repetitions' means over 60 frames).
  {
    set::Sim sim(set::load_engine_config(set::project_root()));
    sim.reset(1);
    struct Variant {
      const char* name;
      int slices, stacks;
      bool skybox;
    };
    const Variant variants[] = {{"model tessellation 28x16", -1, -1, true},
                                {"tessellation 16x8", 16, 8, true},
                                {"16x8, no skybox", 16, 8, false}};
    std::vector<std::vector<double>> ms(std::size(variants));
    auto [w, h] = set::video::parse_size(size);
    for (int k = 0; k < repetitions; ++k)
      for (size_t v = 0; v < std::size(variants); ++v) {
        set::render::RenderOptions ro;
        ro.width = w, ro.height = h, ro.shadows = false;
        ro.numslices = variants[v].slices, ro.numstacks = variants[v].stacks, ro.skybox = variants[v].skybox;
        set::render::Renderer r(sim.model(), sim.index().trunk_body, ro);
        r.render(sim.data()->qpos, "track");
        auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < 60; ++i) r.render(sim.data()->qpos, "track");
        ms[v].push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / 60);
      }
    for (size_t v = 0; v < std::size(variants); ++v)
      std::printf("render only, %-26s %.1f ms a frame (median), %.2f of the model's\n", variants[v].name, median(ms[v]),
                  median(ms[v]) / median(ms[0]));
  }
  std::vector<double> base_speed, now_speed, base_render, now_render, ratios;
  Run first_base{}, first_now{};
  try {
    for (int k = 0; k < repetitions; ++k) {
      std::printf("repetition %d\n", k + 1);
      Run b = run(true), n = run(false);
      base_speed.push_back(b.speed), now_speed.push_back(n.speed);
      base_render.push_back(b.render_ms + b.overlay_ms), now_render.push_back(n.render_ms + n.overlay_ms);
      ratios.push_back(n.speed / b.speed);
      if (k == 0) first_base = std::move(b), first_now = std::move(n);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_record: %s\n", e.what());
    fs::remove(out);
    return 1;
  }
  fs::remove(out);
  std::printf(
      "median speed: baseline %.2fx, now %.2fx real time; ratio now/baseline %.2f (median of per-repetition "
      "ratios %.2f)\n",
      median(base_speed), median(now_speed), median(now_speed) / median(base_speed), median(ratios));
  std::printf("median GL time per frame (render + overlay): baseline %.1f ms, now %.1f ms\n", median(base_render),
              median(now_render));
  std::printf("picture: frame %ld now vs baseline PSNR %.1f dB\n", tap, psnr(first_now.frame, first_base.frame));
  return 0;
}
