#include "engine/live/video/history_render.h"

#include <chrono>
#include <memory>

#include "engine/live/render/renderer.h"
#include "engine/live/video/cpu_overlay.h"
#include "engine/live/video/video_render.h"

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
    render::Renderer renderer(model, trunk_body, video_render_options(width, height, options.shadows));
    std::unique_ptr<CpuOverlayPainter> painter;
    if (options.overlay) painter = std::make_unique<CpuOverlayPainter>(width, height);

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
      renderer.render(f.qpos.data(), options.camera, "", true, i == 0);  // the camera settled at frame 0
      if (!painter) {
        writer.write_frame(renderer.rgb().data());
      } else {
        if (f.time > last_row) {
          plots.add(f.time, f.truth, f.driver_estimate());
          last_row = f.time;
        }
        picture = renderer.rgb();
        painter->paint(picture, overlay_of(f, options.estimator_names), plots);  // as record draws it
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
