#include "engine/live/video/recorder.h"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "common/text.h"
#include "common/bounded_queue.h"
#include "engine/live/render/renderer.h"
#include "engine/live/video/cpu_overlay.h"
#include "engine/live/video/gl_context.h"
#include "engine/live/video/mp4_writer.h"
#include "engine/live/video/overlay.h"
#include "engine/live/video/video_render.h"
#include "engine/robot/estimator_factory.h"
#include "engine/scenario/player.h"

namespace set::video {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

constexpr double kEventShownFor = 2.5;  // s an event stays in the overlay

struct PanelFrame {
  std::vector<double> qpos;
  struct Row {
    double t;
    Privileged truth, estimate;
  };
  std::vector<Row> rows;  // estimator ticks since the previous frame
  PanelOverlay overlay;
};

struct FrameState {
  long index = 0;
  std::vector<PanelFrame> panels;
};

// What the render stage hands the compose stage: each panel's picture and its overlay data.
struct RenderedFrame {
  long index = 0;
  std::vector<std::vector<unsigned char>> rgb;  // per panel, bottom row first
  std::vector<PanelFrame> panels;               // qpos dropped
};

// One episode of the recording: its estimators, driver first, then any the scenario switches to.
struct Panel {
  std::unique_ptr<Episode> episode;
  std::unique_ptr<ScenarioPlayer> player;
  std::vector<std::string> names;
};

PanelFrame snapshot(Panel& p, std::vector<TelemetryRow>&& rows) {
  Episode& e = *p.episode;
  PanelFrame f;
  const mjModel* m = e.sim().model();
  f.qpos.assign(e.sim().data()->qpos, e.sim().data()->qpos + m->nq);
  const double t0 = p.player->start_time();
  for (const auto& r : rows) f.rows.push_back({r.time - t0, r.truth, r.estimates[e.driver()]});
  PanelOverlay& o = f.overlay;
  o.estimator = std::string(e.estimators()[e.driver()]->name());
  o.time = p.player->scenario_time();
  o.state = e.policy().state_name();
  o.skill = e.policy().skill_phase();
  o.command = e.command();
  o.reset_triggers = e.policy().reset_triggers();
  if (p.player->last_event_time() >= 0 && o.time - p.player->last_event_time() < kEventShownFor)
    o.event = p.player->last_event();
  return f;
}

}  // namespace

std::vector<std::string> split_estimators(const std::string& list) {
  const std::vector<std::string> names = split(list);
  for (const auto& name : names)
    if (name.empty()) throw RecordError("--estimator: empty name in '" + list + "' (e.g. set or set,mlp)");
  if (names.size() > 2) throw RecordError("--estimator: at most two estimators side by side, got '" + list + "'");
  return names;
}

std::pair<int, int> parse_size(const std::string& text) {
  size_t x = text.find('x');
  auto bad = [&] { return RecordError("--size: expected WIDTHxHEIGHT such as 1280x720, got '" + text + "'"); };
  if (x == std::string::npos || x == 0 || x + 1 >= text.size()) throw bad();
  auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 5 || s.find_first_not_of("0123456789") != std::string::npos) throw bad();
    return std::stoi(s);
  };
  return {number(text.substr(0, x)), number(text.substr(x + 1))};
}

void check_record_options(const RecordOptions& o) {
  try {
    check_video_format(o.width, o.height, o.fps);
  } catch (const VideoError& e) {
    throw RecordError(std::string(o.fps < 1 || o.fps > 240 ? "--fps: " : "--size: ") + e.what());
  }
  if (o.estimators.size() == 2 && (o.width / 2) < 16) throw RecordError("--size: too narrow for two panels");
  if (!render::is_camera(o.camera))
    throw RecordError("--camera: unknown camera '" + o.camera + "' (" + join(render::camera_names()) + ")");
  if (o.estimators.size() > 2) throw RecordError("--estimator: at most two estimators side by side");
  for (const auto& name : o.estimators) {
    try {
      parse_estimator_name(name);
    } catch (const std::exception& e) {
      throw RecordError(std::string("--estimator: ") + e.what());
    }
  }
  if (o.scenario.empty()) throw RecordError("--scenario: missing (a scenario file such as configs/scenarios/walk.json)");
  try {
    check_output_path(o.out);
  } catch (const VideoError& e) {
    throw RecordError(std::string("--out: ") + e.what());
  }
}

RecordResult record_scenario(const RecordOptions& options) {
  const auto wall_start = Clock::now();
  check_record_options(options);
  EngineConfig engine = load_engine_config(options.root);
  PolicyConfig policy = policy_config_for(engine);  // the randomization switch below does not change it
  policy.learned_walk = options.learned_walk;
  Scenario script;
  try {
    script = read_scenario(resolve_scenario(options.scenario, options.root), policy.command_range);
  } catch (const ScenarioError& e) {
    throw RecordError(std::string("--scenario: ") + e.what());
  }
  const std::vector<std::string> event_estimators = script.event_estimators();

  std::vector<std::string> drivers = options.estimators;
  if (drivers.empty()) drivers.push_back(script.estimator.empty() ? "truth" : script.estimator);
  if (drivers.size() == 2 && !event_estimators.empty())
    throw RecordError("--estimator: " + script.source +
                      " switches estimators during the run (\"estimator\" events); side by side needs one "
                      "driver per panel: record it with a single estimator");

  if (script.randomization) engine.randomization.enabled = *script.randomization;

  RecordResult result;
  std::vector<Panel> panels(drivers.size());
  for (size_t i = 0; i < drivers.size(); ++i) {
    Panel& p = panels[i];
    p.names = {drivers[i]};
    for (const auto& n : event_estimators)
      if (n != drivers[i]) p.names.push_back(n);
    p.episode = std::make_unique<Episode>(engine, policy);
    std::vector<std::string> notes;
    try {
      add_estimators(*p.episode, p.names, options.root, &notes);
    } catch (const std::exception& e) {
      throw RecordError(std::string("--estimator: ") + e.what());
    }
    for (const auto& n : notes) result.notes.push_back(n);
    p.episode->set_driver(0);
    try {
      p.player = std::make_unique<ScenarioPlayer>(*p.episode, script, p.names);
    } catch (const ScenarioError& e) {
      throw RecordError(std::string("--scenario: ") + e.what());
    }
    p.player->reset(options.seed);
    result.drivers.push_back(std::string(p.episode->estimators()[0]->name()));
  }

  const long total = std::lround(script.duration * options.fps);
  if (total < 1) throw RecordError("--scenario: duration " + std::to_string(script.duration) + " s is shorter than one frame");
  result.frames = 0;
  result.duration = static_cast<double>(total) / options.fps;
  result.width = options.width, result.height = options.height, result.fps = options.fps;

  // GL: one renderer per panel (each tracking camera keeps its own smoothing state: MuJoCo moves a
  // tracking camera's lookat a fifth of the way per render). Each Renderer leaves its context
  // current when built: remember it.
  const int panel_w = drivers.size() == 2 ? options.width / 2 : options.width;
  const render::RenderOptions ro = video_render_options(panel_w, options.height, options.shadows);
  std::vector<std::unique_ptr<render::Renderer>> renderers;
  std::vector<GlContextRef> contexts;
  // A copy for all the GL work: the sim's own model changes if an episode diverges and is reset.
  ModelPtr render_model(mj_copyModel(nullptr, panels[0].episode->sim().model()));
  const mjModel* model = render_model.get();
  const int trunk = panels[0].episode->sim().index().trunk_body;
  struct FreeInOwnContext {  // each renderer frees its GL objects with its context current
    std::vector<std::unique_ptr<render::Renderer>>& renderers;
    std::vector<GlContextRef>& contexts;
    ~FreeInOwnContext() {
      for (size_t i = renderers.size(); i-- > 0;) {
        try {
          if (i < contexts.size()) contexts[i].make_current();
        } catch (...) {
        }
        renderers[i].reset();
      }
    }
  } free_gl{renderers, contexts};
  for (size_t i = 0; i < panels.size(); ++i) {
    renderers.push_back(std::make_unique<render::Renderer>(model, trunk, ro));
    contexts.push_back(GlContextRef::current());
  }

  const Mp4Options mp4{.width = options.width, .height = options.height, .fps = options.fps,
                       .ffmpeg = options.ffmpeg, .preset = options.preset, .crf = options.crf};
  Mp4Writer writer(options.out, mp4);  // the temporary file exists from here on

  // Three stages, each on its own thread: the sim steps every panel to each frame's time in
  // lockstep; this thread does all the GL work (render and read back: one thread, because llvmpipe
  // rasterizes every context of a process on one shared rasterizer); the writer thread draws each
  // panel's overlay on the CPU, puts the panels side by side and feeds ffmpeg (a process of its own).
  BoundedQueue<FrameState> states(4);
  BoundedQueue<RenderedFrame> rendered(3);
  std::atomic<double> sim_ms{0}, write_ms{0}, cpu_overlay_ms{0};
  std::atomic<long> written{0};
  auto cancelled = [&] { return options.cancel && options.cancel->load(); };

  std::thread sim([&] {
    try {
      for (long k = 0; k < total && !cancelled(); ++k) {
        auto t0 = Clock::now();
        const double t = static_cast<double>(k) / options.fps;
        FrameState f;
        f.index = k;
        for (auto& p : panels) f.panels.push_back(snapshot(p, p.player->advance_to(t)));
        sim_ms = sim_ms + ms_since(t0);
        if (!states.push(std::move(f))) return;
      }
      states.finish();
    } catch (...) {
      states.finish(std::current_exception());
    }
  });
  std::thread encoder([&] {
    try {
      std::vector<unsigned char> side_by_side;
      std::vector<PlotHistory> histories(panels.size());
      std::vector<std::unique_ptr<CpuOverlayPainter>> overlays;
      if (options.overlay)
        for (size_t i = 0; i < panels.size(); ++i)
          overlays.push_back(std::make_unique<CpuOverlayPainter>(panel_w, options.height));
      RenderedFrame f;
      while (rendered.pop(f)) {
        auto t0 = Clock::now();
        for (size_t i = 0; i < overlays.size(); ++i) {
          for (const auto& r : f.panels[i].rows) histories[i].add(r.t, r.truth, r.estimate);
          overlays[i]->paint(f.rgb[i], f.panels[i].overlay, histories[i]);
        }
        auto t1 = Clock::now();
        cpu_overlay_ms = cpu_overlay_ms + std::chrono::duration<double, std::milli>(t1 - t0).count();
        const std::vector<unsigned char>* frame = &f.rgb[0];
        if (f.rgb.size() > 1) {  // panels left to right, row by row (bottom row first, as GL gives them)
          side_by_side.resize(static_cast<size_t>(options.width) * options.height * 3);
          const size_t row = static_cast<size_t>(panel_w) * 3, out_row = static_cast<size_t>(options.width) * 3;
          for (size_t i = 0; i < f.rgb.size(); ++i)
            for (int y = 0; y < options.height; ++y)
              std::copy_n(f.rgb[i].data() + y * row, row, side_by_side.data() + y * out_row + i * row);
          frame = &side_by_side;
        }
        if (options.frame_tap) options.frame_tap(f.index, *frame);
        writer.write_frame(frame->data());
        write_ms = write_ms + ms_since(t1);
        ++written;
        if (options.progress) options.progress(written, total);
      }
    } catch (...) {
      rendered.close(std::current_exception());
      return;
    }
    rendered.close();
  });
  struct Joiner {  // on any exit: stop every stage and wait for it
    std::thread &sim, &encoder;
    BoundedQueue<FrameState>& states;
    BoundedQueue<RenderedFrame>& rendered;
    ~Joiner() {
      states.close();
      rendered.close();
      if (sim.joinable()) sim.join();
      if (encoder.joinable()) encoder.join();
    }
  } joiner{sim, encoder, states, rendered};

  double render_ms = 0;
  FrameState f;
  while (!cancelled() && states.pop(f)) {
    RenderedFrame out;
    out.index = f.index;
    for (size_t i = 0; i < panels.size(); ++i) {
      auto t0 = Clock::now();
      contexts[i].make_current();
      renderers[i]->render(f.panels[i].qpos.data(), options.camera, "", true, f.index == 0);
      render_ms += ms_since(t0);
      out.rgb.push_back(renderers[i]->rgb());
      f.panels[i].qpos.clear();
      out.panels.push_back(std::move(f.panels[i]));
    }
    if (!rendered.push(std::move(out))) break;  // the writer stage failed
  }
  rendered.finish();
  encoder.join();
  if (auto error = rendered.error()) std::rethrow_exception(error);
  if (auto error = states.error()) std::rethrow_exception(error);
  if (cancelled()) throw RecordError("cancelled: '" + options.out.string() + "' not written");
  result.frames = written;
  if (result.frames != total) throw std::runtime_error("the recording stopped early");
  writer.finish();

  for (size_t i = 0; i < panels.size(); ++i) {
    for (const auto& r : panels[i].player->refusals()) result.notes.push_back(result.drivers[i] + ": " + r);
    if (panels[i].episode->sim().divergences() > 0)
      result.notes.push_back(result.drivers[i] + ": the simulation diverged " +
                             std::to_string(panels[i].episode->sim().divergences()) + " time(s) and was reset");
    const Episode& episode = *panels[i].episode;
    for (const auto& f : episode.estimator_faults())
      result.notes.push_back(result.drivers[i] + ": estimator " + f.name + " failed at " +
                             seconds_text(f.time - panels[i].player->start_time()) +
                             ": its estimate was not finite (held at its last finite value from then on)");
  }
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  result.speed = result.duration / result.wall_seconds;
  result.sim_ms = sim_ms / total;
  result.render_ms = render_ms / total;
  result.compose_ms = cpu_overlay_ms / total;
  result.encode_wait_ms = write_ms / total;
  return result;
}

}  // namespace set::video
