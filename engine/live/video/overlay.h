#pragma once
// The overlay burned into recorded videos (and the compositor that puts one or two rendered
// panels into a frame): per panel, estimated-vs-true trunk height h and forward velocity vx plots
// (MuJoCo's mjvFigure / mjr_figure), and a text block with the driving estimator, sim time,
// FSM state and skill phase, the command and the latest scenario event.
//
// PlotHistory, PanelOverlay and overlay_text are shared with the CPU overlay (cpu_overlay.h), which
// is what record draws. The GL drawing here (mjr_figure, mjr_overlay) is the old way, 2.5-4 ms of
// the GL thread a frame at 640x480 in llvmpipe, kept as bench_record's baseline (RecordOptions::gl_overlay) and for
// history_render.
//
// Two ways to burn it in with GL. OverlayPainter (the faster): in the Renderer's own
// GL context, straight over the frame it has just rendered, then read back. FrameCompositor (the
// fallback, and for any RGB picture, e.g. the web session's frames): its own OSMesa context and
// mjrContext; the picture is drawn in with mjr_drawPixels (about 2 ms at 640x480), the overlay over
// it, the frame read back with mjr_readPixels. Both give bottom-row-first RGB. Every call to one of
// them must come from one thread; FrameCompositor::begin() makes its context current, and the
// caller makes a renderer's context current again before rendering with it (GlContextRef).
#include <mujoco/mujoco.h>

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "engine/policy/command.h"
#include "engine/live/video/gl_context.h"
#include "estimator/estimator.h"

namespace set::video {

// Estimator-tick samples for the plots: the last window_s seconds.
class PlotHistory {
 public:
  explicit PlotHistory(double window_s = 4.0) : window_(window_s) {}
  void add(double t, const Privileged& truth, const Privileged& estimate);
  void clear() { samples_.clear(); }
  double window() const { return window_; }
  struct Sample {
    float t, h_true, h_est, vx_true, vx_est;
  };
  const std::deque<Sample>& samples() const { return samples_; }

 private:
  double window_;
  std::deque<Sample> samples_;
};

struct PanelOverlay {
  std::string estimator;  // the driver's name, e.g. "set:walk"
  double time = 0;        // s, scenario time
  std::string state;      // FSM state (locomotion, skill, recover, ...)
  std::string skill;      // skill phase ("" outside a skill)
  Command command;
  std::string event;      // the latest scenario event, shown for a while after it happened
  int reset_triggers = 0;
};

// The text block of a panel, two columns (labels, values), as mjr_overlay draws it; compact: three
// short lines for a small panel.
void overlay_text(const PanelOverlay& overlay, std::string& labels, std::string& values, bool compact = false);

// Draws one panel's overlay (plots and text) into the current framebuffer at viewport.
void draw_panel_overlay(const PanelOverlay& overlay, const PlotHistory& plots, mjrRect viewport, mjvFigure& fig_h,
                        mjvFigure& fig_vx, const mjrContext* context);

// The overlay drawn straight over the picture a Renderer has just rendered, in the renderer's own GL
// context and framebuffer (which MuJoCo leaves bound after mjr_readPixels), then read back: no copy
// of the picture through GL. Made and used with that renderer's context current, on its thread.
// The first paint checks that the bound framebuffer does hold the renderer's picture (it would not
// with multisampling); if not, paint() returns false and the caller composes with FrameCompositor.
class OverlayPainter {
 public:
  OverlayPainter(const mjModel* model, int width, int height);
  ~OverlayPainter();  // with the same context current
  OverlayPainter(const OverlayPainter&) = delete;
  OverlayPainter& operator=(const OverlayPainter&) = delete;

  // rendered: the renderer's rgb() for the frame now in its framebuffer. out: the frame with the
  // overlay, width × height × 3, bottom row first. False (out untouched) when it cannot paint in place.
  bool paint(const std::vector<unsigned char>& rendered, const PanelOverlay& overlay, const PlotHistory& plots,
             std::vector<unsigned char>& out);
  // True once a paint found the renderer's picture in the bound framebuffer: from then on the
  // renderer need not read its frame back (paint reads the frame with the overlay once).
  bool verified() const { return verified_ > 0; }

 private:
  int width_, height_;
  mjModel* model_ = nullptr;
  mjrContext context_;
  bool context_made_ = false;
  int verified_ = 0;  // 0: not yet, 1: in place works, -1: it does not
  std::unique_ptr<mjvFigure> fig_h_, fig_vx_;
};

class FrameCompositor {
 public:
  // Makes its own GL context (current afterwards) with an off-screen buffer of width × height.
  // model supplies MuJoCo's fonts and limits. Throws std::runtime_error when GL fails.
  FrameCompositor(const mjModel* model, int width, int height);
  ~FrameCompositor();
  FrameCompositor(const FrameCompositor&) = delete;
  FrameCompositor& operator=(const FrameCompositor&) = delete;

  void begin();  // makes the compositor's context current and selects its buffer
  // Draws an RGB image (w × h, bottom row first) with its lower-left corner at (left, bottom).
  void draw_image(const unsigned char* rgb, int w, int h, int left, int bottom);
  // Draws one panel's overlay into the rectangle.
  void draw_overlay(const PanelOverlay& overlay, const PlotHistory& plots, mjrRect viewport);
  // Reads the frame back: width × height × 3 bytes, bottom row first.
  const std::vector<unsigned char>& end();

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
  GlContextRef self_;
  int width_, height_;
  mjModel* model_ = nullptr;
  mjrContext context_;
  bool context_made_ = false;
  std::unique_ptr<mjvFigure> fig_h_, fig_vx_;
  std::vector<unsigned char> rgb_;
};

}  // namespace set::video
