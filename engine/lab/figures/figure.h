#pragma once
// The drawing toolkit of the lab's PNG figures, on Cairo: a canvas that saves to PNG, a panel that
// maps data to pixels with its frame and ticks, a colour palette, a legend. Every figure of the
// evaluation report and of the training runs is drawn with it.
#include <cairo.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace set::figure {

struct Colour {
  double r, g, b;
};
// The i-th colour of a ten-colour palette (it wraps around).
Colour palette(size_t i);

// A white Cairo image surface; save() writes it as a PNG (std::runtime_error naming the file when
// it cannot).
class Canvas {
 public:
  Canvas(int width, int height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  cairo_t* cr() { return cr_; }
  void save(const std::filesystem::path& file);
  void text(double x, double y, const std::string& s, double size = 12, bool centred = false);
  void colour(const Colour& c, double alpha = 1) { cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha); }

 private:
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

// A number in three significant digits ("%.3g").
std::string number(double v);

// A plot area with data ranges; maps data to pixels and draws its frame and end labels.
struct Panel {
  double x, y, w, h;      // pixels
  double x0, x1, y0, y1;  // data
  double px(double v) const { return x + (v - x0) / (x1 - x0) * w; }
  double py(double v) const { return y + h - (v - y0) / (y1 - y0) * h; }
  // The box, the zero line, the y ends' labels, the label; the x ends' labels unless x_end_labels
  // is false (a log axis labels its own ticks).
  void frame(Canvas& c, const std::string& label, bool x_end_labels = true) const;
};

// A step of 1, 2 or 5 × 10^k that cuts [lo, hi] into at most about eight parts.
double tick_step(double lo, double hi);
// Tick marks, light grid lines and labels at every step of the x axis between its two ends.
void draw_x_ticks(Canvas& c, const Panel& p);
// On a panel whose x is log10 of the value: light grid lines and labels at 1, 2 and 5 × 10^k.
void draw_log_x_ticks(Canvas& c, const Panel& p);
// Pads [lo, hi] by 5 % on each side (an empty range first becomes one unit wide).
void widen(double& lo, double& hi);
// Colour swatches with their names in a row from (x, y).
void legend(Canvas& c, double x, double y, const std::vector<std::pair<std::string, Colour>>& entries);

}  // namespace set::figure
