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

namespace {

bool cancelled(const RecordOptions& options) { return options.cancel && options.cancel->load(); }

Scenario read_record_scenario(const RecordOptions& options, const PolicyConfig& policy) {
  try {
    return read_scenario(resolve_scenario(options.scenario, options.root), policy.command_range);
  } catch (const ScenarioError& e) {
    throw RecordError(std::string("--scenario: ") + e.what());
  }
}

// Each panel's driver: the --estimator list, else the scenario's "estimator", else truth.
std::vector<std::string> panel_drivers(const RecordOptions& options, const Scenario& script,
                                       const std::vector<std::string>& event_estimators) {
  std::vector<std::string> drivers = options.estimators;
  if (drivers.empty()) drivers.push_back(script.estimator.empty() ? "truth" : script.estimator);
  if (drivers.size() == 2 && !event_estimators.empty())
    throw RecordError("--estimator: " + script.source +
                      " switches estimators during the run (\"estimator\" events); side by side needs one "
                      "driver per panel: record it with a single estimator");
  return drivers;
}

// The panel's episode with its driver first and the estimators the scenario switches to, its
// player reset to the seed; the estimators' notes and the driver's resolved name go to result.
void set_up_panel(Panel& p, const std::string& driver, const std::vector<std::string>& event_estimators,
                  const EngineConfig& engine, const PolicyConfig& policy, const Scenario& script,
                  const RecordOptions& options, RecordResult& result) {
  p.names = {driver};
  for (const auto& n : event_estimators)
    if (n != driver) p.names.push_back(n);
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

long frame_count(const Scenario& script, int fps) {
  const long total = std::lround(script.duration * fps);
  if (total < 1)
    throw RecordError("--scenario: duration " + std::to_string(script.duration) + " s is shorter than one frame");
  return total;
}

// One renderer per panel (each tracking camera keeps its own smoothing state: MuJoCo moves a
// tracking camera's lookat a fifth of the way per render), all on a copy of the model (the sim's
// own model changes if an episode diverges and is reset). Each renderer leaves its context current
// when built, is made current again to render, and frees its GL objects with it current.
class PanelRenderers {
 public:
  PanelRenderers(const Sim& sim, const render::RenderOptions& ro, size_t count)
      : model_(mj_copyModel(nullptr, sim.model())) {
    try {
      for (size_t i = 0; i < count; ++i) {
        renderers_.push_back(std::make_unique<render::Renderer>(model_.get(), sim.index().trunk_body, ro));
        contexts_.push_back(GlContextRef::current());
      }
    } catch (...) {
      free_in_own_contexts();
      throw;
    }
  }
  ~PanelRenderers() { free_in_own_contexts(); }
  PanelRenderers(const PanelRenderers&) = delete;
  PanelRenderers& operator=(const PanelRenderers&) = delete;

  void render(size_t i, const double* qpos, const std::string& camera, bool first_frame) {
    contexts_[i].make_current();
    renderers_[i]->render(qpos, camera, "", true, first_frame);
  }
  const std::vector<unsigned char>& rgb(size_t i) const { return renderers_[i]->rgb(); }

 private:
  void free_in_own_contexts() {
    for (size_t i = renderers_.size(); i-- > 0;) {
      try {
        if (i < contexts_.size()) contexts_[i].make_current();
      } catch (...) {
      }
      renderers_[i].reset();
    }
  }

  ModelPtr model_;
  std::vector<std::unique_ptr<render::Renderer>> renderers_;
  std::vector<GlContextRef> contexts_;
};

// What the sim and writer stages measure and count, read once both have stopped.
struct StageTimes {
  std::atomic<double> sim_ms{0}, write_ms{0}, cpu_overlay_ms{0};
  std::atomic<long> written{0};
};

// The sim stage: steps every panel to each frame's time in lockstep and hands on their states.
void step_panels(std::vector<Panel>& panels, const RecordOptions& options, long total, BoundedQueue<FrameState>& states,
                 StageTimes& times) {
  try {
    for (long k = 0; k < total && !cancelled(options); ++k) {
      auto t0 = Clock::now();
      const double t = static_cast<double>(k) / options.fps;
      FrameState f;
      f.index = k;
      for (auto& p : panels) f.panels.push_back(snapshot(p, p.player->advance_to(t)));
      times.sim_ms = times.sim_ms + ms_since(t0);
      if (!states.push(std::move(f))) return;
    }
    states.finish();
  } catch (...) {
    states.finish(std::current_exception());
  }
}

// The panels left to right, row by row (bottom row first, as GL gives them), into out.
void place_side_by_side(const std::vector<std::vector<unsigned char>>& rgb, int panel_w, int width, int height,
                        std::vector<unsigned char>& out) {
  out.resize(static_cast<size_t>(width) * height * 3);
  const size_t row = static_cast<size_t>(panel_w) * 3, out_row = static_cast<size_t>(width) * 3;
  for (size_t i = 0; i < rgb.size(); ++i)
    for (int y = 0; y < height; ++y) std::copy_n(rgb[i].data() + y * row, row, out.data() + y * out_row + i * row);
}

// The writer stage: draws each panel's overlay, puts the panels side by side and feeds the encoder.
void compose_and_write(const RecordOptions& options, size_t panel_count, int panel_w, long total,
                       BoundedQueue<RenderedFrame>& rendered, Mp4Writer& writer, StageTimes& times) {
  try {
    std::vector<unsigned char> side_by_side;
    std::vector<PlotHistory> histories(panel_count);
    std::vector<std::unique_ptr<CpuOverlayPainter>> overlays;
    if (options.overlay)
      for (size_t i = 0; i < panel_count; ++i)
        overlays.push_back(std::make_unique<CpuOverlayPainter>(panel_w, options.height));
    RenderedFrame f;
    while (rendered.pop(f)) {
      auto t0 = Clock::now();
      for (size_t i = 0; i < overlays.size(); ++i) {
        for (const auto& r : f.panels[i].rows) histories[i].add(r.t, r.truth, r.estimate);
        overlays[i]->paint(f.rgb[i], f.panels[i].overlay, histories[i]);
      }
      auto t1 = Clock::now();
      times.cpu_overlay_ms = times.cpu_overlay_ms + std::chrono::duration<double, std::milli>(t1 - t0).count();
      const std::vector<unsigned char>* frame = &f.rgb[0];
      if (f.rgb.size() > 1) {
        place_side_by_side(f.rgb, panel_w, options.width, options.height, side_by_side);
        frame = &side_by_side;
      }
      if (options.frame_tap) options.frame_tap(f.index, *frame);
      writer.write_frame(frame->data());
      times.write_ms = times.write_ms + ms_since(t1);
      ++times.written;
      if (options.progress) options.progress(times.written, total);
    }
  } catch (...) {
    rendered.close(std::current_exception());
    return;
  }
  rendered.close();
}

// The render stage, on this thread: each frame state's panels rendered and read back, handed to
// the writer stage. Returns the milliseconds spent rendering.
double render_frames(const RecordOptions& options, PanelRenderers& renderers, size_t panel_count,
                     BoundedQueue<FrameState>& states, BoundedQueue<RenderedFrame>& rendered) {
  double render_ms = 0;
  FrameState f;
  while (!cancelled(options) && states.pop(f)) {
    RenderedFrame out;
    out.index = f.index;
    for (size_t i = 0; i < panel_count; ++i) {
      auto t0 = Clock::now();
      renderers.render(i, f.panels[i].qpos.data(), options.camera, f.index == 0);
      render_ms += ms_since(t0);
      out.rgb.push_back(renderers.rgb(i));
      f.panels[i].qpos.clear();
      out.panels.push_back(std::move(f.panels[i]));
    }
    if (!rendered.push(std::move(out))) break;  // the writer stage failed
  }
  return render_ms;
}

// Three stages, each on its own thread: the sim steps every panel to each frame's time in
// lockstep; this thread does all the GL work (render and read back: one thread, because llvmpipe
// rasterizes every context of a process on one shared rasterizer); the writer thread draws each
// panel's overlay on the CPU, puts the panels side by side and feeds ffmpeg (a process of its own).
// Returns the milliseconds spent rendering; rethrows what stopped a stage.
double run_stages(const RecordOptions& options, std::vector<Panel>& panels, PanelRenderers& renderers, int panel_w,
                  long total, Mp4Writer& writer, StageTimes& times) {
  BoundedQueue<FrameState> states(4);
  BoundedQueue<RenderedFrame> rendered(3);
  std::thread sim([&] { step_panels(panels, options, total, states, times); });
  std::thread encoder([&] { compose_and_write(options, panels.size(), panel_w, total, rendered, writer, times); });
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

  const double render_ms = render_frames(options, renderers, panels.size(), states, rendered);
  rendered.finish();
  encoder.join();
  if (auto error = rendered.error()) std::rethrow_exception(error);
  if (auto error = states.error()) std::rethrow_exception(error);
  if (cancelled(options)) throw RecordError("cancelled: '" + options.out.string() + "' not written");
  return render_ms;
}

// Each panel's refused requests, divergences and estimator faults, named after its driver.
void add_panel_notes(const std::vector<Panel>& panels, RecordResult& result) {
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
}

}  // namespace

RecordResult record_scenario(const RecordOptions& options) {
  const auto wall_start = Clock::now();
  check_record_options(options);
  EngineConfig engine = load_engine_config(options.root);
  PolicyConfig policy = policy_config_for(engine);  // the randomization switch below does not change it
  policy.learned_walk = options.learned_walk;
  const Scenario script = read_record_scenario(options, policy);
  const std::vector<std::string> event_estimators = script.event_estimators();
  const std::vector<std::string> drivers = panel_drivers(options, script, event_estimators);
  if (script.randomization) engine.randomization.enabled = *script.randomization;

  RecordResult result;
  std::vector<Panel> panels(drivers.size());
  for (size_t i = 0; i < drivers.size(); ++i)
    set_up_panel(panels[i], drivers[i], event_estimators, engine, policy, script, options, result);
  const long total = frame_count(script, options.fps);
  result.frames = 0;
  result.duration = static_cast<double>(total) / options.fps;
  result.width = options.width, result.height = options.height, result.fps = options.fps;

  const int panel_w = drivers.size() == 2 ? options.width / 2 : options.width;
  PanelRenderers renderers(panels[0].episode->sim(), video_render_options(panel_w, options.height, options.shadows),
                           panels.size());
  const Mp4Options mp4{.width = options.width, .height = options.height, .fps = options.fps,
                       .ffmpeg = options.ffmpeg, .preset = options.preset, .crf = options.crf};
  Mp4Writer writer(options.out, mp4);  // the temporary file exists from here on
  StageTimes times;
  const double render_ms = run_stages(options, panels, renderers, panel_w, total, writer, times);
  result.frames = times.written;
  if (result.frames != total) throw std::runtime_error("the recording stopped early");
  writer.finish();

  add_panel_notes(panels, result);
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  result.speed = result.duration / result.wall_seconds;
  result.sim_ms = times.sim_ms / total;
  result.render_ms = render_ms / total;
  result.compose_ms = times.cpu_overlay_ms / total;
  result.encode_wait_ms = times.write_ms / total;
  return result;
}

}  // namespace set::video
