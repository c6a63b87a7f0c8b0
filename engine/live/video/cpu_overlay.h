#pragma once
// The overlay burned into recorded videos, drawn on the CPU (OverlayCanvas, Cairo) straight into a
// panel's read-back RGB frame, so GL only renders the scene: per panel, estimated-vs-true trunk
// height h and forward velocity vx plots along the bottom (truth solid, estimate dashed, a legend
// in each plot's title row), and a text block top left with the driving estimator, sim time, FSM
// state and skill phase, the command and the latest scenario event (overlay_text).
// Every MP4 with an overlay goes through it: `record` (on its writer thread) and "save the last
// 20 s" (engine/live/video/history_render.h). Drawing on the CPU keeps the GL thread, which llvmpipe
// shares between every context of a process, for the scene.
#include <vector>

#include "engine/live/video/overlay.h"
#include "engine/live/video/overlay_canvas.h"

namespace set::video {

// Where one plot sits in a panel and what its axes span.
struct PlotAxes {
  PixelRect figure;           // the plot's box: title row, tick labels and pane
  PixelRect pane;             // where the data are drawn
  double t_lo = 0, t_hi = 1;  // s: the plot history's window, ending at the panel's time
  double y_lo = 0, y_hi = 1;  // a fixed range, widened to the data in the window
  double x_pixel(double t) const { return pane.x + (t - t_lo) / (t_hi - t_lo) * pane.width; }
  double y_pixel(double v) const { return pane.y + (y_hi - v) / (y_hi - y_lo) * pane.height; }
};

struct PanelLayout {
  bool compact = false;   // a small panel (under 480 × 360): short titles, three lines of text
  double font_size = 12;  // pixels, the text block's
  bool plots = false;     // false when the panel is too small for them
  PlotAxes h, vx;
};

// The layout of a width × height panel for this overlay and these plots (the y ranges follow the data).
PanelLayout panel_layout(int width, int height, const PanelOverlay& overlay, const PlotHistory& plots);

// Draws one panel's overlay over its frame; one per panel size, reused for every frame.
class CpuOverlayPainter {
 public:
  CpuOverlayPainter(int width, int height);  // throws std::invalid_argument outside 16..4096 pixels

  // rgb: width × height × 3, bottom row first; drawn over in place.
  void paint(std::vector<unsigned char>& rgb, const PanelOverlay& overlay, const PlotHistory& plots);

 private:
  void draw_plot(const PlotAxes& axes, const PlotHistory& plots, bool vx, const PanelLayout& layout);
  OverlayCanvas canvas_;
  std::vector<PlotPoint> truth_, estimate_;  // reused between frames
};

}  // namespace set::video
