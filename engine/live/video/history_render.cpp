#include "engine/live/video/history_render.h"

#include <chrono>
#include <memory>

#include "engine/live/render/renderer.h"
#include "engine/live/video/gl_context.h"
#include "engine/live/video/overlay.h"

namespace set::video {

namespace {

constexpr double kEventShownFor = 2.5;  // s a request stays in the overlay (as in record)

PanelOverlay overlay_of(const session::HistoryFrame& f, const std::vector<std::string>& names) {
  PanelOverlay o;
  o.estimator = f.driver >= 0 && f.driver < static_cast<int>(names.size()) ? names[static_cast<size_t>(f.driver)] : "";
  o.time = f.time;
  o.state = state_name(f.state);
  o.skill = f.skill_phase.data();
  o.command = f.command;
  o.reset_triggers = f.reset_triggers;
  if (f.event[0] != '\0' && f.event_time >= 0 && f.time - f.event_time < kEventShownFor) o.event = f.event.data();
  return o;
}

// The GL objects of one thread's rendering, freed in their own contexts whatever happens.
struct Gl {
  std::unique_ptr<render::Renderer> renderer;
  GlContextRef context;  // the renderer's
  std::unique_ptr<OverlayPainter> painter;
  std::unique_ptr<FrameCompositor> fallback;  // only if painting in place does not work here
  ~Gl() {
    try {
      if (fallback) {
        fallback->begin();
        fallback.reset();
      }
      if (context.valid()) context.make_current();
    } catch (...) {
    }
    painter.reset();
    renderer.reset();
  }
};

}  // namespace

HistoryRenderResult render_history(const mjModel* model, int trunk_body,
                                   const std::vector<session::HistoryFrame>& frames, Mp4Writer& writer,
                                   const HistoryRenderOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  HistoryRenderResult result;
  const int width = writer.options().width, height = writer.options().height;
  const long total = static_cast<long>(frames.size());
  try {
    if (frames.empty()) throw VideoError("no states to render");
    if (!render::is_camera(options.camera)) throw VideoError("unknown camera '" + options.camera + "'");
    render::RenderOptions ro;
    ro.width = width;
    ro.height = height;
    ro.shadows = options.shadows;
    ro.numslices = options.numslices;
    ro.numstacks = options.numstacks;
    Gl gl;
    gl.renderer = std::make_unique<render::Renderer>(model, trunk_body, ro);  // its context is current now
    gl.context = GlContextRef::current();
    if (options.overlay) gl.painter = std::make_unique<OverlayPainter>(model, width, height);

    PlotHistory plots;
    uint64_t episode = frames.front().episode;
    double last_row = -1;
    std::vector<unsigned char> picture;
    for (long i = 0; i < total; ++i) {
      if (options.cancel && options.cancel->load()) throw VideoError("cancelled");
      const session::HistoryFrame& f = frames[static_cast<size_t>(i)];
      if (f.episode != episode) {  // a reset within the clip: the plots start again
        plots.clear();
        episode = f.episode;
        last_row = -1;
      }
      gl.context.make_current();
      if (i == 0 && options.camera != "fixed")  // let the tracking camera's smoothing settle
        for (int w = 0; w < options.camera_warmup; ++w) gl.renderer->render(f.qpos.data(), options.camera, "", false);
      // Once the painter knows the picture is in the framebuffer, it reads the frame back itself.
      const bool read_back = !gl.painter || !gl.painter->verified();
      gl.renderer->render(f.qpos.data(), options.camera, "", read_back);
      if (!gl.painter) {
        writer.write_frame(gl.renderer->rgb().data());
      } else {
        if (f.row_time >= 0 && f.row_time > last_row) {
          plots.add(f.row_time, f.truth, f.estimate);
          last_row = f.row_time;
        }
        const PanelOverlay o = overlay_of(f, options.estimator_names);
        if (!gl.painter->paint(gl.renderer->rgb(), o, plots, picture)) {
          if (!gl.fallback) {
            gl.fallback = std::make_unique<FrameCompositor>(model, width, height);
            result.notes.push_back("overlay: composed through a second GL context (cannot paint in place here)");
          }
          gl.fallback->begin();
          gl.fallback->draw_image(gl.renderer->rgb().data(), width, height, 0, 0);
          gl.fallback->draw_overlay(o, plots, mjrRect{0, 0, width, height});
          picture = gl.fallback->end();
        }
        writer.write_frame(picture.data());
      }
      ++result.frames;
      if (options.progress) options.progress(result.frames, total);
    }
  } catch (const VideoError&) {
    writer.abort();
    throw;
  } catch (const std::exception& e) {
    writer.abort();
    throw VideoError(std::string("rendering failed: ") + e.what());
  }
  writer.finish();  // throws VideoError (file removed) if ffmpeg failed
  result.render_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace set::video
