// set-inspector record: a scenario rendered headless to an MP4 (engine/live/video/recorder.h).
#include <stdlib.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "app/commands.h"
#include "app/policy_flag.h"
#include "app/stop_signals.h"
#include "common/paths.h"
#include "common/progress_bar.h"
#include "common/text.h"
#include "engine/live/render/renderer.h"
#include "engine/live/video/mp4_writer.h"
#include "engine/live/video/recorder.h"

namespace set::app {

namespace {

int run_record(const cli::Args& args) {
  video::RecordOptions options;
  options.root = default_root();
  options.scenario = args.str("scenario");
  options.out = args.str("out");
  if (options.out.empty()) throw cli::UsageError("--out: missing (the MP4 to write)");
  try {
    if (!args.str("estimator").empty()) options.estimators = video::split_estimators(args.str("estimator"));
    auto [w, h] = video::parse_size(args.str("size"));
    options.width = w, options.height = h;
  } catch (const video::RecordError& e) {
    throw cli::UsageError(e.what());
  }
  PolicyConfig learned;
  const std::string policy = apply_policy_flag(args, options.root, learned);
  options.learned_walk = learned.learned_walk;
  if (args.has("seed") && !args.str("seed").empty())
    options.seed = static_cast<uint64_t>(args.integer("seed", 0, 1LL << 62));
  args.read("fps", options.fps, 1, 240);
  options.camera = args.str("camera");
  options.overlay = !args.on("no-overlay");
  options.shadows = args.on("shadows");
  args.read("crf", options.crf, 0, 51);

  std::unique_ptr<ProgressBar> bar;
  bool quiet = args.on("quiet");
  options.progress = [&](long done, long total) {
    if (quiet) return;
    if (!bar) bar = std::make_unique<ProgressBar>(true, "record", total);
    bar->set(done, "frames");
  };
  options.cancel = &stop_requested();
  // A batch job: let llvmpipe rasterize on both cores (serve keeps it to one, for the live sim).
  // Set LP_NUM_THREADS to choose otherwise.
  setenv("LP_NUM_THREADS", "2", 0);
  StopSignals stop_signals;
  video::RecordResult r;
  try {
    r = video::record_scenario(options);
  } catch (const video::RecordError& e) {
    bar.reset();
    if (stop_requested()) {
      std::cerr << "set-inspector record: stopped by a signal; " << options.out.string() << " not written\n";
      return 130;
    }
    throw cli::UsageError(e.what());
  }
  bar.reset();
  const std::string drivers = join(r.drivers, " | ");
  std::printf("record: wrote %s: %ld frames, %dx%d at %d fps, %.2f s; policy %s, driver %s\n", options.out.c_str(),
              r.frames, r.width, r.height, r.fps, r.duration, policy.c_str(), drivers.c_str());
  std::printf(
      "record: %.1f s wall, %.2fx real time (per frame: sim %.1f ms on its thread, render %.1f ms, "
      "overlay %.1f ms, to ffmpeg %.1f ms)\n",
      r.wall_seconds, r.speed, r.sim_ms, r.render_ms, r.compose_ms, r.encode_wait_ms);
  for (const auto& n : r.notes) std::printf("record: note: %s\n", n.c_str());
  return 0;
}

}  // namespace

cli::Command record_command() {
  const std::string cameras = join(render::camera_names(), "|");
  return {"record",
          "Render a scenario headless to an MP4 video.",
          "Render a scenario headless to an MP4 video. The run is deterministic and paced by sim time:\n"
          "fps x duration frames, frame k at k/fps s, whatever the machine's speed. The overlay shows\n"
          "estimated-vs-true trunk height and forward velocity, the FSM state and skill, the driving\n"
          "estimator, sim time and the command. Needs the ffmpeg program (Debian package ffmpeg).\n\n"
          "example: set-inspector record --scenario configs/scenarios/showcase.json --estimator set,kf \\\n"
          "           --out showcase.mp4",
          {
              {"scenario", "FILE",
               "scenario file (seed, duration, timed events); a bare name such as showcase means "
               "configs/scenarios/showcase.json",
               ""},
              {"estimator", "NAME[,NAME2]",
               "estimator driving the policy (truth, none, kf, set, set:walk, mlp, ...); two names: the same "
               "scenario and seed with each driving, side by side (default: the scenario's, else truth)",
               ""},
              {"out", "FILE.mp4", "the video to write (H.264, yuv420p, +faststart); replaced if it exists", ""},
              policy_flag(),
              cli::seed_flag("episode seed (default: the scenario's)", ""),
              {"fps", "N", "frames per second of sim time", "30"},
              {"size", "WxH", "frame size, even numbers; side by side: two panels of W/2 x H", "1280x720"},
              {"camera", "NAME",
               "camera: " + cameras + " (track follows from behind-left; side, front, top follow; fixed stays put)",
               "track"},
              {"no-overlay", "", "no plots and text burned in: the bare render", ""},
              {"shadows", "", "render shadows (about 2x the software-rendering cost, as in serve)", ""},
              {"crf", "N", "x264 quality, 0..51 (lower: better, bigger)", "18"},
              cli::quiet_flag(),
          },
          run_record};
}

}  // namespace set::app
