#include "engine/lab/evaluation/plots.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>

#include "engine/lab/evaluation/paper_report.h"
#include "engine/lab/figures/figure.h"

namespace set {

using namespace figure;

namespace {

namespace fs = std::filesystem;

const char* kTargets[4] = {"h (m)", "vx (m/s)", "vy (m/s)", "vz (m/s)"};

}  // namespace

void write_trace_csv(const fs::path& file, const Trace& trace) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << "time";
  for (const char* t : {"h", "vx", "vy", "vz"}) out << ",truth_" << t;
  for (const auto& n : trace.names)
    for (const char* t : {"h", "vx", "vy", "vz"}) out << "," << n << "_" << t;
  out << ",in_window,fallen\n";
  for (size_t i = 0; i < trace.time.size(); ++i) {
    out << trace.time[i];
    for (double v : trace.truth[i]) out << "," << v;
    for (const auto& e : trace.estimates[i])
      for (double v : e) out << "," << v;
    out << "," << trace.in_window[i] << "," << trace.fallen[i] << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

void plot_trace(const fs::path& file, const Trace& trace, const std::string& title,
                const std::vector<std::string>& shown_names) {
  const int width = 1100, panel_h = 150, top = 50, gap = 28;
  Canvas c(width, top + 4 * (panel_h + gap) + 20);
  cairo_set_source_rgb(c.cr(), 0, 0, 0);
  c.text(20, 24, title, 15);
  std::vector<size_t> shown;
  std::vector<std::pair<std::string, Colour>> entries = {{"truth", {0, 0, 0}}};
  for (size_t e = 0; e < trace.names.size(); ++e)
    if (trace.names[e] != "none" && trace.names[e] != "truth" &&
        (shown_names.empty() ||
         std::find(shown_names.begin(), shown_names.end(), trace.names[e]) != shown_names.end())) {
      shown.push_back(e);
      entries.push_back({trace.names[e], palette(shown.size() - 1)});
    }
  legend(c, 20, top - 6, entries);
  if (trace.time.empty()) {
    c.save(file);
    return;
  }
  for (int k = 0; k < 4; ++k) {
    Panel p{70,
            top + k * (panel_h + gap) + 8.0,
            width - 90.0,
            static_cast<double>(panel_h),
            trace.time.front(),
            std::max(trace.time.back(), trace.time.front() + 1e-3),
            1e9,
            -1e9};
    for (size_t i = 0; i < trace.time.size(); ++i) {
      p.y0 = std::min(p.y0, trace.truth[i][k]), p.y1 = std::max(p.y1, trace.truth[i][k]);
      for (size_t e : shown)
        p.y0 = std::min(p.y0, trace.estimates[i][e][k]), p.y1 = std::max(p.y1, trace.estimates[i][e][k]);
    }
    widen(p.y0, p.y1);
    for (size_t i = 0; i + 1 < trace.time.size(); ++i)
      if (trace.in_window[i] || trace.fallen[i]) {
        cairo_set_source_rgba(c.cr(), trace.fallen[i] ? 0.9 : 1.0, trace.fallen[i] ? 0.9 : 0.93,
                              trace.fallen[i] ? 0.9 : 0.7, 1);
        cairo_rectangle(c.cr(), p.px(trace.time[i]), p.y, p.px(trace.time[i + 1]) - p.px(trace.time[i]) + 0.5, p.h);
        cairo_fill(c.cr());
      }
    draw_x_ticks(c, p);  // under the lines
    auto line = [&](auto value, const Colour& colour, double width_px) {
      c.colour(colour);
      cairo_set_line_width(c.cr(), width_px);
      for (size_t i = 0; i < trace.time.size(); ++i) {
        double x = p.px(trace.time[i]), y = p.py(value(i));
        if (i == 0)
          cairo_move_to(c.cr(), x, y);
        else
          cairo_line_to(c.cr(), x, y);
      }
      cairo_stroke(c.cr());
    };
    for (size_t s = 0; s < shown.size(); ++s)
      line([&](size_t i) { return trace.estimates[i][shown[s]][k]; }, palette(s), 1.2);
    line([&](size_t i) { return trace.truth[i][k]; }, {0, 0, 0}, 1.6);
    p.frame(c, std::string(kTargets[k]) + (k == 3 ? "   time (s) →" : ""));
  }
  c.save(file);
}

void plot_error_histograms(const fs::path& file, const std::vector<TrialLog>& logs, const std::string& title) {
  std::vector<std::string> names;
  std::map<std::string, std::array<ErrorHistogram, 4>> sums;
  for (const auto& log : logs)
    for (const auto& e : log.estimators) {
      if (e.name == "truth" || e.name == "none") continue;
      if (!sums.count(e.name)) {
        names.push_back(e.name);
        sums[e.name] = e.histogram;
        for (auto& h : sums[e.name]) h.counts.fill(0);
      }
      for (int k = 0; k < 4; ++k)
        for (int b = 0; b < ErrorHistogram::kBins; ++b) sums[e.name][k].counts[b] += e.histogram[k].counts[b];
    }
  const int width = 1100, panel_w = 500, panel_h = 220, top = 60;
  Canvas c(width, top + 2 * (panel_h + 40) + 10);
  cairo_set_source_rgb(c.cr(), 0, 0, 0);
  c.text(20, 24, title, 15);
  std::vector<std::pair<std::string, Colour>> entries;
  for (size_t i = 0; i < names.size(); ++i) entries.push_back({names[i], palette(i)});
  legend(c, 20, top - 12, entries);
  for (int k = 0; k < 4; ++k) {
    const double limit = names.empty() ? 1 : sums[names[0]][k].limit;
    Panel p{70.0 + (k % 2) * (panel_w + 30),
            top + (k / 2) * (panel_h + 40.0),
            static_cast<double>(panel_w),
            static_cast<double>(panel_h),
            -limit,
            limit,
            0,
            1e-9};
    std::vector<std::array<double, ErrorHistogram::kBins>> fractions;
    for (const auto& n : names) {
      std::array<double, ErrorHistogram::kBins> f{};
      int64_t total = 0;
      for (auto v : sums[n][k].counts) total += v;
      for (int b = 0; b < ErrorHistogram::kBins; ++b)
        f[b] = total ? static_cast<double>(sums[n][k].counts[b]) / total : 0;
      for (double v : f) p.y1 = std::max(p.y1, v * 1.05);
      fractions.push_back(f);
    }
    const double bin = 2 * limit / ErrorHistogram::kBins;
    for (size_t i = 0; i < names.size(); ++i) {
      c.colour(palette(i));
      cairo_set_line_width(c.cr(), 1.4);
      cairo_move_to(c.cr(), p.px(-limit), p.py(0));
      for (int b = 0; b < ErrorHistogram::kBins; ++b) {
        cairo_line_to(c.cr(), p.px(-limit + b * bin), p.py(fractions[i][b]));
        cairo_line_to(c.cr(), p.px(-limit + (b + 1) * bin), p.py(fractions[i][b]));
      }
      cairo_line_to(c.cr(), p.px(limit), p.py(0));
      cairo_stroke(c.cr());
    }
    p.frame(c, std::string("error ") + kTargets[k] + " (end bins hold the outliers)");
  }
  c.save(file);
}

void plot_cross_transfer(const fs::path& file, const CrossTransfer& cross) {
  const int cell = 46, left = 120, top = 90, rows = static_cast<int>(cross.trained_on.size());
  const int columns = static_cast<int>(cross.applied_to.size()) * 4, map_w = columns * cell;
  Canvas c(left + 2 * map_w + 80, top + rows * cell + 70);
  cairo_set_source_rgb(c.cr(), 0, 0, 0);
  c.text(20, 24, "Fig. 4 analogue: shadow RMSE, trained on (rows) / applied to (columns), truth driving", 15);
  // Colour scale per target: log10 RMSE over every value shown for that target.
  std::array<double, 4> lo{1e9, 1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9, -1e9};
  for (const auto& row : cross.cells)
    for (const auto& cl : row)
      for (int k = 0; k < 4; ++k) {
        for (auto [ok, v] : {std::pair{cl.set_ok, cl.set[k]}, {cl.mlp_ok, cl.mlp[k]}})
          if (ok && v > 0) lo[k] = std::min(lo[k], std::log10(v)), hi[k] = std::max(hi[k], std::log10(v));
      }
  for (int m = 0; m < 2; ++m) {
    const double x0 = left + m * (map_w + 40.0);
    cairo_set_source_rgb(c.cr(), 0, 0, 0);
    c.text(x0 + map_w / 2.0, 50, m == 0 ? "SET" : "MLP", 14, true);
    for (size_t a = 0; a < cross.applied_to.size(); ++a)
      c.text(x0 + (a * 4 + 2) * cell, top - 22, cross.applied_to[a], 12, true);
    for (int col = 0; col < columns; ++col) c.text(x0 + (col + 0.5) * cell, top - 6, kTargets[col % 4], 9, true);
    for (int r = 0; r < rows; ++r) {
      if (m == 0) c.text(10, top + (r + 0.6) * cell, cross.trained_on[r], 12);
      for (int col = 0; col < columns; ++col) {
        const CrossCell& cl = cross.cells[r][col / 4];
        const int k = col % 4;
        const bool ok = m == 0 ? cl.set_ok : cl.mlp_ok;
        const double v = m == 0 ? cl.set[k] : cl.mlp[k];
        const double x = x0 + col * cell, y = top + r * cell;
        if (ok && v > 0) {
          double f = hi[k] > lo[k] ? (std::log10(v) - lo[k]) / (hi[k] - lo[k]) : 0.5;
          cairo_set_source_rgb(c.cr(), 0.2 + 0.8 * f, 0.35 + 0.45 * (1 - f), 0.9 - 0.7 * f);
        } else {
          cairo_set_source_rgb(c.cr(), 0.88, 0.88, 0.88);
        }
        cairo_rectangle(c.cr(), x + 1, y + 1, cell - 2, cell - 2);
        cairo_fill(c.cr());
        if (m == 0 && cl.set_ok && cl.mlp_ok && cl.set_vs_mlp[k] != Verdict::NoDifference) {
          if (cl.set_vs_mlp[k] == Verdict::Better)
            cairo_set_source_rgb(c.cr(), 0.85, 0, 0);
          else
            cairo_set_source_rgb(c.cr(), 0, 0.2, 0.9);
          cairo_set_line_width(c.cr(), 2.5);
          cairo_rectangle(c.cr(), x + 2, y + 2, cell - 4, cell - 4);
          cairo_stroke(c.cr());
        }
        cairo_set_source_rgb(c.cr(), 0, 0, 0);
        if (ok) c.text(x + cell / 2.0, y + cell / 2.0 + 4, number(v), 9, true);
      }
      for (size_t a = 0; a < cross.applied_to.size(); ++a) {  // the reason, across the 4 cells it covers
        const CrossCell& cl = cross.cells[r][a];
        if (m == 0 ? cl.set_ok : cl.mlp_ok) continue;
        cairo_set_source_rgb(c.cr(), 0.25, 0.25, 0.25);
        c.text(x0 + (a * 4 + 2) * cell, top + r * cell + cell / 2.0 + 4, cl.why, 11, true);
      }
    }
  }
  const std::string text = "SET vs MLP (paired 95 %): " + verdict_counts_text(cross.paper) + " paper cells; walk row " +
                           verdict_counts_text(cross.walk) + ". Red: SET better, blue: worse.";
  c.text(20, top + rows * cell + 40, text, 12);
  c.save(file);
}

void plot_speed_sweeps(const fs::path& file, const std::vector<SpeedSweep>& sweeps, double bar) {
  const int width = 760, height = 460;
  Canvas c(width, height);
  cairo_set_source_rgb(c.cr(), 0, 0, 0);
  c.text(20, 24, "Skill success against the running speed at the request (Wilson 95 % bars)", 15);
  double lo = 0, hi = 1, floor = bar;
  for (const auto& s : sweeps)
    for (const auto& cell : s.cells)
      lo = std::min(lo, cell.speed), hi = std::max(hi, cell.speed), floor = std::min(floor, cell.success_ci[0]);
  // The rate axis from a tenth below the lowest interval (and the bar) to 1.
  Panel p{70, 70, width - 110.0, height - 130.0, lo - 0.1, hi + 0.1, std::floor(10 * floor - 0.5) / 10, 1.0};
  p.frame(c, "");
  cairo_set_source_rgb(c.cr(), 0, 0, 0);
  c.text(p.x - 52, p.y + p.h / 2, "success", 10);
  draw_x_ticks(c, p);
  cairo_set_source_rgb(c.cr(), 0, 0, 0);
  c.text(p.x + p.w / 2, p.y + p.h + 32, "running speed at the request (m/s)", 12, true);
  // The acceptance bar, dashed.
  const double dash[] = {5, 4};
  cairo_set_dash(c.cr(), dash, 2, 0);
  cairo_set_source_rgb(c.cr(), 0.5, 0.5, 0.5);
  cairo_move_to(c.cr(), p.x, p.py(bar));
  cairo_line_to(c.cr(), p.x + p.w, p.py(bar));
  cairo_stroke(c.cr());
  cairo_set_dash(c.cr(), nullptr, 0, 0);
  c.text(p.x + 6, p.py(bar) + 14, number(100 * bar) + " %", 10);
  std::vector<std::pair<std::string, Colour>> entries;
  for (size_t i = 0; i < sweeps.size(); ++i) {
    const auto& s = sweeps[i];
    entries.push_back({s.skill + " (" + s.estimator + ")", palette(i)});
    c.colour(palette(i));
    cairo_set_line_width(c.cr(), 2);
    const double offset = (static_cast<double>(i) - (sweeps.size() - 1) / 2.0) * 0.012;  // bars side by side
    for (size_t k = 0; k < s.cells.size(); ++k) {
      const SpeedCell& cell = s.cells[k];
      const double x = p.px(cell.speed + offset), y = p.py(cell.rate());
      if (k == 0)
        cairo_move_to(c.cr(), x, y);
      else
        cairo_line_to(c.cr(), x, y);
    }
    cairo_stroke(c.cr());
    cairo_set_line_width(c.cr(), 1.2);
    for (const auto& cell : s.cells) {
      const double x = p.px(cell.speed + offset);
      cairo_move_to(c.cr(), x, p.py(cell.success_ci[0]));
      cairo_line_to(c.cr(), x, p.py(cell.success_ci[1]));
      cairo_stroke(c.cr());
      cairo_arc(c.cr(), x, p.py(cell.rate()), 3, 0, 2 * M_PI);
      cairo_fill(c.cr());
    }
  }
  legend(c, 20, 52, entries);
  c.save(file);
}

}  // namespace set
