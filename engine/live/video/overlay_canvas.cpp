#include "engine/live/video/overlay_canvas.h"

#include <cairo.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>

namespace set::video {

struct OverlayCanvas::Cairo {
  cairo_surface_t* surface = nullptr;  // CAIRO_FORMAT_RGB24: one uint32 0x00RRGGBB per pixel
  cairo_t* cr = nullptr;
  ~Cairo() {
    if (cr) cairo_destroy(cr);
    if (surface) cairo_surface_destroy(surface);
  }
};

OverlayCanvas::OverlayCanvas(int width, int height)
    : cairo_(std::make_unique<Cairo>()), width_(width), height_(height) {
  if (width < 1 || height < 1 || width > 4096 || height > 4096)
    throw std::invalid_argument("overlay canvas size must be within 1..4096 pixels");
  cairo_->surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_->cr = cairo_create(cairo_->surface);
  if (cairo_status(cairo_->cr) != CAIRO_STATUS_SUCCESS) throw std::runtime_error("Cairo: cannot make a canvas");
  cairo_select_font_face(cairo_->cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_line_join(cairo_->cr, CAIRO_LINE_JOIN_ROUND);
}

OverlayCanvas::~OverlayCanvas() = default;

namespace {

PixelRect clipped(PixelRect r, int width, int height) {
  const int x0 = std::clamp(r.x, 0, width), y0 = std::clamp(r.y, 0, height);
  const int x1 = std::clamp(r.x + r.width, 0, width), y1 = std::clamp(r.y + r.height, 0, height);
  return {x0, y0, x1 - x0, y1 - y0};
}

}  // namespace

void OverlayCanvas::load(const unsigned char* rgb, PixelRect region) {
  const PixelRect r = clipped(region, width_, height_);
  if (r.width <= 0 || r.height <= 0) return;
  cairo_surface_flush(cairo_->surface);
  unsigned char* data = cairo_image_surface_get_data(cairo_->surface);
  const int stride = cairo_image_surface_get_stride(cairo_->surface);
  for (int y = r.y; y < r.y + r.height; ++y) {
    const unsigned char* src = rgb + (static_cast<size_t>(height_ - 1 - y) * width_ + r.x) * 3;  // bottom row first
    auto* dst = reinterpret_cast<uint32_t*>(data + static_cast<size_t>(y) * stride) + r.x;
    for (int x = 0; x < r.width; ++x, src += 3) dst[x] = uint32_t(src[0]) << 16 | uint32_t(src[1]) << 8 | src[2];
  }
  cairo_surface_mark_dirty_rectangle(cairo_->surface, r.x, r.y, r.width, r.height);
  loaded_.push_back(r);
}

void OverlayCanvas::store(unsigned char* rgb) {
  cairo_surface_flush(cairo_->surface);
  const unsigned char* data = cairo_image_surface_get_data(cairo_->surface);
  const int stride = cairo_image_surface_get_stride(cairo_->surface);
  for (const PixelRect& r : loaded_)
    for (int y = r.y; y < r.y + r.height; ++y) {
      unsigned char* dst = rgb + (static_cast<size_t>(height_ - 1 - y) * width_ + r.x) * 3;
      const auto* src = reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(y) * stride) + r.x;
      for (int x = 0; x < r.width; ++x, dst += 3) {
        dst[0] = static_cast<unsigned char>(src[x] >> 16);
        dst[1] = static_cast<unsigned char>(src[x] >> 8);
        dst[2] = static_cast<unsigned char>(src[x]);
      }
    }
  loaded_.clear();
}

void OverlayCanvas::fill(PixelRect rect, Colour c) {
  cairo_t* cr = cairo_->cr;
  cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
  cairo_rectangle(cr, rect.x, rect.y, rect.width, rect.height);
  cairo_fill(cr);
}

void OverlayCanvas::polyline(const std::vector<PlotPoint>& points, PixelRect clip, Colour c, double line_width,
                             double dash) {
  if (points.size() < 2) return;
  cairo_t* cr = cairo_->cr;
  cairo_save(cr);
  cairo_rectangle(cr, clip.x, clip.y, clip.width, clip.height);
  cairo_clip(cr);
  cairo_move_to(cr, points[0].x, points[0].y);
  for (size_t i = 1; i < points.size(); ++i) cairo_line_to(cr, points[i].x, points[i].y);
  if (dash > 0) cairo_set_dash(cr, &dash, 1, 0);
  cairo_set_line_width(cr, line_width);
  cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
  cairo_stroke(cr);
  cairo_restore(cr);  // also drops the dash and the clip
}

void OverlayCanvas::line(PlotPoint from, PlotPoint to, Colour c, double line_width) {
  cairo_t* cr = cairo_->cr;
  cairo_move_to(cr, from.x, from.y);
  cairo_line_to(cr, to.x, to.y);
  cairo_set_line_width(cr, line_width);
  cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
  cairo_stroke(cr);
}

double OverlayCanvas::text(double x, double y, const std::string& s, double size, Colour c) {
  cairo_t* cr = cairo_->cr;
  cairo_set_font_size(cr, size);
  cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
  double end_x, end_y;
  cairo_get_current_point(cr, &end_x, &end_y);
  cairo_new_path(cr);
  return end_x - x;
}

double OverlayCanvas::text_width(const std::string& s, double size) {
  cairo_set_font_size(cairo_->cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cairo_->cr, s.c_str(), &e);
  return e.x_advance;
}

}  // namespace set::video
