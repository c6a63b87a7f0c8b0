#include "engine/lab/figures/figure.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace set::figure {

Colour palette(size_t i) {
  static const Colour colours[] = {{0.12, 0.47, 0.71}, {1.0, 0.50, 0.05},  {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16},
                                   {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50},
                                   {0.74, 0.74, 0.13}, {0.09, 0.75, 0.81}};
  return colours[i % (sizeof colours / sizeof colours[0])];
}

Canvas::Canvas(int width, int height)
    : surface_(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height)), cr_(cairo_create(surface_)) {
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
}

Canvas::~Canvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

void Canvas::save(const std::filesystem::path& file) {
  cairo_surface_flush(surface_);
  if (cairo_surface_write_to_png(surface_, file.c_str()) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cannot write " + file.string());
}

void Canvas::text(double x, double y, const std::string& s, double size, bool centred) {
  cairo_set_font_size(cr_, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr_, s.c_str(), &e);
  cairo_move_to(cr_, centred ? x - e.width / 2 - e.x_bearing : x, y);
  cairo_show_text(cr_, s.c_str());
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

void Panel::frame(Canvas& c, const std::string& label, bool x_end_labels) const {
  cairo_t* cr = c.cr();
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x, y, w, h);
  cairo_stroke(cr);
  if (y0 < 0 && y1 > 0) {
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_move_to(cr, x, py(0));
    cairo_line_to(cr, x + w, py(0));
    cairo_stroke(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  c.text(x - 52, y + 10, number(y1), 10);
  c.text(x - 52, y + h, number(y0), 10);
  if (x_end_labels) {
    c.text(x, y + h + 13, number(x0), 10);
    c.text(x + w - 30, y + h + 13, number(x1), 10);
  }
  c.text(x + 4, y + 14, label, 12);
}

double tick_step(double lo, double hi) {
  const double raw = (hi - lo) / 8, base = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * base >= raw) return m * base;
  return 10 * base;
}

namespace {

// A light vertical grid line at data x = t; its pixel column.
double grid_line(Canvas& c, const Panel& p, double t) {
  cairo_t* cr = c.cr();
  const double x = std::round(p.px(t)) + 0.5;
  cairo_set_line_width(cr, 1);
  cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
  cairo_move_to(cr, x, p.y);
  cairo_line_to(cr, x, p.y + p.h);
  cairo_stroke(cr);
  return x;
}

}  // namespace

void draw_x_ticks(Canvas& c, const Panel& p) {
  if (!(p.x1 > p.x0)) return;
  cairo_t* cr = c.cr();
  const double step = tick_step(p.x0, p.x1);
  // Ticks at whole multiples of the step (k · step, so that none reads "-0" or drifts).
  for (long k = std::lround(std::ceil(p.x0 / step)); k * step <= p.x1 + 1e-9; ++k) {
    const double t = static_cast<double>(k) * step;
    const double x = grid_line(c, p, t);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    cairo_move_to(cr, x, p.y + p.h);
    cairo_line_to(cr, x, p.y + p.h + 4);
    cairo_stroke(cr);
    if (p.px(t) - p.x < 30 || p.x + p.w - p.px(t) < 40) continue;  // the end labels are there
    cairo_set_source_rgb(cr, 0, 0, 0);
    c.text(x - 8, p.y + p.h + 13, number(t), 10);
  }
}

void draw_log_x_ticks(Canvas& c, const Panel& p) {
  for (int k = static_cast<int>(std::floor(p.x0)); k <= static_cast<int>(std::ceil(p.x1)); ++k)
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, k), t = std::log10(v);
      if (t < p.x0 - 1e-9 || t > p.x1 + 1e-9) continue;
      const double x = grid_line(c, p, t);
      cairo_set_source_rgb(c.cr(), 0, 0, 0);
      c.text(x, p.y + p.h + 13, number(v), 10, true);
    }
}

void widen(double& lo, double& hi) {
  if (!(hi > lo)) lo -= 0.5, hi += 0.5;
  double pad = 0.05 * (hi - lo);
  lo -= pad, hi += pad;
}

void legend(Canvas& c, double x, double y, const std::vector<std::pair<std::string, Colour>>& entries) {
  for (const auto& [name, colour] : entries) {
    c.colour(colour);
    cairo_rectangle(c.cr(), x, y - 9, 14, 4);
    cairo_fill(c.cr());
    cairo_set_source_rgb(c.cr(), 0, 0, 0);
    c.text(x + 18, y - 4, name, 11);
    x += 26 + 7.0 * name.size();
  }
}

}  // namespace set::figure
