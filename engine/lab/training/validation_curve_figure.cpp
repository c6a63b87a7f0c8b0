#include "engine/lab/training/validation_curve_figure.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/lab/figures/figure.h"

namespace set {

using namespace figure;

void plot_validation_curve(const std::filesystem::path& file, const TrainResult& result, const std::string& title,
                           const std::string& loss_name) {
  std::vector<double> steps, val, best, train;  // per validation; train: the mean since the previous one
  double sum = 0;
  int count = 0;
  for (const auto& p : result.curve) {
    sum += p.train_loss;
    ++count;
    if (p.val_loss < 0) continue;
    steps.push_back(p.step);
    val.push_back(p.val_loss);
    best.push_back(p.best_val_loss);
    train.push_back(sum / count);
    sum = 0;
    count = 0;
  }
  const int width = 720, height = 400;
  Canvas c(width, height);
  cairo_set_source_rgb(c.cr(), 0, 0, 0);
  c.text(20, 24, title, 15);
  const std::vector<double>* series[3] = {&val, &best, &train};
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto* s : series)
    for (double v : *s)
      if (v > 0 && std::isfinite(v)) lo = std::min(lo, std::log10(v)), hi = std::max(hi, std::log10(v));
  if (!(lo <= hi)) lo = hi = 0;
  widen(lo, hi);
  const double x1 = steps.empty() ? 1 : std::max(1.0, steps.back());
  Panel p{80, 60, width - 110.0, height - 120.0, 0, x1, lo, hi};
  draw_x_ticks(c, p);
  p.frame(c, "log10 " + loss_name);
  cairo_set_source_rgb(c.cr(), 0, 0, 0);
  c.text(p.x + p.w / 2, p.y + p.h + 32, "optimizer step", 11, true);
  for (int k = 0; k < 3; ++k) {
    c.colour(palette(k));
    cairo_set_line_width(c.cr(), 1.5);
    bool started = false;
    for (size_t j = 0; j < steps.size(); ++j) {
      const double v = (*series[k])[j];
      if (!(v > 0 && std::isfinite(v))) continue;
      const double x = p.px(steps[j]), y = p.py(std::log10(v));
      if (!started) cairo_move_to(c.cr(), x, y);
      else cairo_line_to(c.cr(), x, y);
      started = true;
    }
    cairo_stroke(c.cr());
  }
  legend(c, 20, 46,
         {{"validation", palette(0)}, {"best validation", palette(1)}, {"training (mean between validations)", palette(2)}});
  c.save(file);
}

}  // namespace set
