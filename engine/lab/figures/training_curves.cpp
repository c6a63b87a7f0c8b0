#include "engine/lab/figures/training_curves.h"

#include <algorithm>
#include <cmath>

#include "engine/lab/figures/figure.h"

namespace set {

using namespace figure;

void plot_training_curves(const std::filesystem::path& file, const std::vector<TrainingCurve>& curves, const std::string& title) {
  const int width = 960, height = 360;
  Canvas c(width, height);
  cairo_set_source_rgb(c.cr(), 0, 0, 0);
  c.text(20, 24, title, 15);
  double x1 = 0;
  for (const auto& r : curves)
    if (!r.steps.empty()) x1 = std::max(x1, r.steps.back() / 1e6);
  if (!(x1 > 0)) x1 = 1;
  const std::vector<double> TrainingCurve::*series[3] = {&TrainingCurve::mean_return, &TrainingCurve::vx_rmse,
                                                         &TrainingCurve::vy_rmse};
  const char* labels[3] = {"mean episode return", "vx tracking RMSE (m/s)", "vy tracking RMSE (m/s)"};
  const double gap = 75, pw = (width - 70.0 - 20 - 2 * gap) / 3;  // the y labels sit in the gaps
  for (int k = 0; k < 3; ++k) {
    double lo = 0, hi = 0;
    for (const auto& r : curves)
      for (double v : r.*series[k])
        if (std::isfinite(v)) hi = std::max(hi, v), lo = std::min(lo, v);
    widen(lo, hi);
    Panel p{70 + k * (pw + gap), 60, pw, height - 120.0, 0, x1, lo, hi};
    draw_x_ticks(c, p);
    p.frame(c, labels[k]);
    cairo_set_source_rgb(c.cr(), 0, 0, 0);
    c.text(p.x + p.w / 2, p.y + p.h + 32, "environment steps (millions)", 11, true);
    for (size_t i = 0; i < curves.size(); ++i) {
      const auto& r = curves[i];
      const std::vector<double>& v = r.*series[k];
      // A running mean over 1 % of the run smooths the per-iteration noise.
      const size_t n = std::min(v.size(), r.steps.size()), window = std::max<size_t>(1, n / 100);
      c.colour(palette(i));
      cairo_set_line_width(c.cr(), 1.5);
      double sum = 0;
      for (size_t j = 0; j < n; ++j) {
        sum += v[j];
        if (j >= window) sum -= v[j - window];
        const double y = p.py(sum / static_cast<double>(std::min(j + 1, window))), x = p.px(r.steps[j] / 1e6);
        if (j == 0)
          cairo_move_to(c.cr(), x, y);
        else
          cairo_line_to(c.cr(), x, y);
      }
      cairo_stroke(c.cr());
    }
  }
  std::vector<std::pair<std::string, Colour>> entries;
  for (size_t i = 0; i < curves.size(); ++i) entries.push_back({curves[i].name, palette(i)});
  legend(c, 20, 46, entries);
  c.save(file);
}

}  // namespace set
