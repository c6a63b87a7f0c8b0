#include "engine/live/video/cpu_overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace set::video {

namespace {

const Colour kFigure{0.05, 0.05, 0.08, 0.55}, kPane{0.0, 0.0, 0.0, 0.35}, kGrid{1, 1, 1, 0.18};
const Colour kText{1, 1, 1, 1}, kLabel{0.75, 0.78, 0.85, 1}, kTick{0.85, 0.85, 0.85, 1};
const Colour kTruth{0.3, 0.95, 0.4, 1}, kEstimate{1.0, 0.55, 0.1, 1};
constexpr double kLineWidth = 2, kDash = 6;

// Fixed y ranges, widened while the data in the window leave them.
constexpr double kHRange[2] = {0.0, 0.6}, kVxRange[2] = {-0.5, 2.5};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  size_t at = 0;
  while (true) {
    size_t nl = text.find('\n', at);
    lines.push_back(text.substr(at, nl == std::string::npos ? std::string::npos : nl - at));
    if (nl == std::string::npos) return lines;
    at = nl + 1;
  }
}

std::string format(const char* f, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

PanelLayout panel_layout(int width, int height, const PanelOverlay& overlay, const PlotHistory& plots) {
  PanelLayout l;
  l.compact = width < 480 || height < 360;
  l.font_size = std::clamp(std::min(height / 34.0, width / 30.0), 9.0, 28.0);
  // Two plots side by side along the bottom, each about 47 % of the panel wide and 30 % high.
  const int margin = std::max(2, width / 100);
  const int fig_w = (width - 3 * margin) / 2, fig_h = static_cast<int>(height * 0.30);
  l.plots = fig_w >= 100 && fig_h >= 60;
  const double t_hi = std::max(plots.window(), overlay.time), t_lo = t_hi - plots.window();
  const double tick_size = 0.85 * l.font_size;
  const int pad = std::max(2, static_cast<int>(0.3 * tick_size));
  for (int k = 0; k < 2; ++k) {
    PlotAxes& a = k == 0 ? l.h : l.vx;
    a.figure = {margin + k * (fig_w + margin), height - margin - fig_h, fig_w, fig_h};
    const int title_h = static_cast<int>(std::ceil(1.4 * tick_size));
    const int y_labels_w = static_cast<int>(std::ceil(2.9 * tick_size));  // "-0.50" in the tick font
    const int x_labels_h = static_cast<int>(std::ceil(1.3 * tick_size));
    a.pane = {a.figure.x + pad + y_labels_w, a.figure.y + pad + title_h, 0, 0};
    a.pane.width = a.figure.x + a.figure.width - pad - a.pane.x;
    a.pane.height = a.figure.y + a.figure.height - pad - x_labels_h - a.pane.y;
    a.t_lo = t_lo, a.t_hi = t_hi;
    const double* range = k == 0 ? kHRange : kVxRange;
    a.y_lo = range[0], a.y_hi = range[1];
    for (const auto& s : plots.samples()) {
      if (s.t < t_lo || s.t > t_hi) continue;
      const float values[2] = {k == 0 ? s.h_true : s.vx_true, k == 0 ? s.h_est : s.vx_est};
      for (float v : values)
        if (std::isfinite(v)) a.y_lo = std::min<double>(a.y_lo, v), a.y_hi = std::max<double>(a.y_hi, v);
    }
    const double widen = 0.05 * (a.y_hi - a.y_lo);  // a line at the data's extreme stays inside the pane
    if (a.y_lo < range[0]) a.y_lo -= widen;
    if (a.y_hi > range[1]) a.y_hi += widen;
  }
  return l;
}

CpuOverlayPainter::CpuOverlayPainter(int width, int height) : canvas_(width, height) {
  if (width < 16 || height < 16) throw std::invalid_argument("overlay size must be within 16..4096 pixels");
}

void CpuOverlayPainter::paint(std::vector<unsigned char>& rgb, const PanelOverlay& overlay, const PlotHistory& plots) {
  const int width = canvas_.width(), height = canvas_.height();
  if (rgb.size() != static_cast<size_t>(width) * height * 3)
    throw std::invalid_argument("overlay: the frame is not " + std::to_string(width) + "x" + std::to_string(height));
  const PanelLayout layout = panel_layout(width, height, overlay, plots);

  // The text block: labels in one column, values in the next, on a translucent box.
  std::string label_text, value_text;
  overlay_text(overlay, label_text, value_text, layout.compact);
  const auto labels = lines_of(label_text), values = lines_of(value_text);
  const double fs = layout.font_size, line_h = std::round(1.35 * fs), pad = std::round(0.5 * fs);
  double label_w = 0, value_w = 0;
  for (const auto& s : labels) label_w = std::max(label_w, canvas_.text_width(s, fs));
  for (const auto& s : values) value_w = std::max(value_w, canvas_.text_width(s, fs));
  const size_t rows = std::max(labels.size(), values.size());
  const int margin = std::max(2, width / 100);
  const PixelRect box{margin, margin, static_cast<int>(std::ceil(2 * pad + label_w + fs + value_w)),
                      static_cast<int>(std::ceil(2 * pad + rows * line_h))};

  canvas_.load(rgb.data(), box);
  if (layout.plots) {
    canvas_.load(rgb.data(), layout.h.figure);
    canvas_.load(rgb.data(), layout.vx.figure);
  }
  canvas_.fill(box, kFigure);
  for (size_t i = 0; i < rows; ++i) {
    const double baseline = box.y + pad + i * line_h + 0.95 * fs;
    if (i < labels.size()) canvas_.text(box.x + pad, baseline, labels[i], fs, kLabel);
    if (i < values.size()) canvas_.text(box.x + pad + label_w + fs, baseline, values[i], fs, kText);
  }
  if (layout.plots) {
    draw_plot(layout.h, plots, false, layout);
    draw_plot(layout.vx, plots, true, layout);
  }
  canvas_.store(rgb.data());
}

void CpuOverlayPainter::draw_plot(const PlotAxes& a, const PlotHistory& plots, bool vx, const PanelLayout& layout) {
  const double fs = 0.85 * layout.font_size;
  const PixelRect& f = a.figure;
  const PixelRect& p = a.pane;
  canvas_.fill(f, kFigure);
  canvas_.fill(p, kPane);

  // Title left, legend right in the title row: a swatch of each line and its name. The long title
  // gives way to the short one where the two would meet.
  const double title_y = f.y + std::max(2.0, 0.3 * fs) + 1.05 * fs;
  const double swatch = std::round(1.6 * fs), gap = std::round(0.4 * fs);
  const double legend_w = canvas_.text_width("true", fs) + canvas_.text_width("est.", fs) + 2 * swatch + 4 * gap;
  const char* title = vx ? "forward velocity vx [m/s]" : "trunk height h [m]";
  if (layout.compact || canvas_.text_width(title, fs) + 2 * gap + legend_w > p.width) title = vx ? "vx [m/s]" : "h [m]";
  canvas_.text(p.x, title_y, title, fs, kText);
  double x = p.x + p.width - canvas_.text_width("est.", fs);
  canvas_.text(x, title_y, "est.", fs, kText);
  x -= gap + swatch;
  canvas_.polyline({{x, title_y - 0.35 * fs}, {x + swatch, title_y - 0.35 * fs}}, f, kEstimate, kLineWidth, swatch / 3);
  x -= 2 * gap + canvas_.text_width("true", fs);
  canvas_.text(x, title_y, "true", fs, kText);
  x -= gap + swatch;
  canvas_.line({x, title_y - 0.35 * fs}, {x + swatch, title_y - 0.35 * fs}, kTruth, kLineWidth);

  // Grid and tick labels: y in four steps, t at every whole second.
  for (int i = 0; i <= 4; ++i) {
    const double v = a.y_lo + (a.y_hi - a.y_lo) * i / 4, y = std::round(a.y_pixel(v)) + 0.5;
    canvas_.line({double(p.x), y}, {double(p.x + p.width), y}, kGrid, 1);
    const std::string label = format("%.2f", v);
    canvas_.text(p.x - 0.3 * fs - canvas_.text_width(label, fs), y + 0.35 * fs, label, fs, kTick);
  }
  const double every = layout.compact ? 2 : 1;  // s between time labels
  for (double t = std::ceil(a.t_lo); t <= a.t_hi + 1e-9; t += 1) {
    const double xt = std::round(a.x_pixel(t)) + 0.5;
    canvas_.line({xt, double(p.y)}, {xt, double(p.y + p.height)}, kGrid, 1);
    if (std::fmod(t, every) != 0) continue;
    const std::string label = format("%.0f", t);
    const double half = 0.5 * canvas_.text_width(label, fs);
    if (xt + half > f.x + f.width) continue;  // would be cut at the plot's edge
    canvas_.text(xt - half, p.y + p.height + 1.05 * fs, label, fs, kTick);
  }

  truth_.clear(), estimate_.clear();
  for (const auto& s : plots.samples()) {
    if (s.t < a.t_lo || s.t > a.t_hi) continue;
    const double xs = a.x_pixel(s.t), v_true = vx ? s.vx_true : s.h_true, v_est = vx ? s.vx_est : s.h_est;
    if (std::isfinite(v_true)) truth_.push_back({xs, a.y_pixel(v_true)});
    if (std::isfinite(v_est)) estimate_.push_back({xs, a.y_pixel(v_est)});
  }
  canvas_.polyline(truth_, p, kTruth, kLineWidth);
  canvas_.polyline(estimate_, p, kEstimate, kLineWidth, kDash);
}

}  // namespace set::video
