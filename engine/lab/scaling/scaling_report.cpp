#include "engine/lab/scaling/scaling_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/text.h"
#include "engine/lab/scaling/study_text.h"
#include "estimator/observation_names.h"
#include "estimator/train/huber_loss.h"
#include "engine/lab/figures/figure.h"

namespace set {

namespace fs = std::filesystem;

namespace {

using study_text::csv_number;
using study_text::fixed;
using study_text::kUnits;
using study_text::rmse_of;
using study_text::ticks_of;
using study_text::write_text;
const std::array<std::string, kPrivDim>& kTargets = privileged_names();

ScalingPoint point_of(int size, const std::vector<SquaredErrors>& set_records,
                      const std::vector<SquaredErrors>& mlp_records, const BootstrapOptions& bootstrap) {
  ScalingPoint p;
  p.size = size;
  p.set_ticks = ticks_of(set_records);
  p.mlp_ticks = ticks_of(mlp_records);
  p.records = static_cast<int>(set_records.size());
  p.available = !set_records.empty() && set_records.size() == mlp_records.size() && p.set_ticks > 0 && p.mlp_ticks > 0;
  if (!p.available) return p;
  p.set_rmse = rmse_of(set_records);
  p.mlp_rmse = rmse_of(mlp_records);
  p.set_interval = rmse_intervals(set_records, bootstrap);
  p.mlp_interval = rmse_intervals(mlp_records, bootstrap);
  p.difference = paired_rmse_difference(set_records, mlp_records, bootstrap);
  return p;
}

std::vector<SquaredErrors> in_loop_records(const JobScores& job, bool window) {
  std::vector<SquaredErrors> out;
  for (const auto& run : job.in_loop) {
    const auto& records = window ? run.window : run.whole;
    out.insert(out.end(), records.begin(), records.end());
  }
  return out;
}

std::string verdict_text(Verdict v) {
  switch (v) {
    case Verdict::Better:
      return "SET better";
    case Verdict::Worse:
      return "SET worse";
    default:
      return "no difference";
  }
}

std::string dataset_line(const TrainingSources& data) {
  std::vector<std::string> parts;
  for (const auto& s : data.sources)
    parts.push_back("`" + s.dir.generic_string() + "` (" + s.hash + ", " + std::to_string(s.episodes) + " episodes, " +
                    std::to_string(s.rows) + " rows" + (s.task.empty() ? "" : ", task " + s.task) + ")");
  return join(parts, ", ");
}

}  // namespace

std::vector<ScalingMeasure> scaling_measures(const std::vector<int>& sizes,
                                             const std::vector<std::vector<JobScores>>& scores, uint64_t seed) {
  BootstrapOptions bootstrap;
  bootstrap.seed = seed;
  std::vector<ScalingMeasure> measures = {{"shadow", "Shadow RMSE on the held-out episodes, whole episodes", {}},
                                          {"shadow_window", "Shadow RMSE on the held-out episodes, skill rows", {}},
                                          {"in_loop", "In-loop RMSE (the model driving the policy), whole trials", {}},
                                          {"in_loop_window", "In-loop RMSE, skill windows", {}}};
  for (size_t s = 0; s < sizes.size(); ++s) {
    const JobScores &a = scores[s][0], &b = scores[s][1];
    measures[0].points.push_back(
        point_of(sizes[s], whole_errors(a.autoregressive), whole_errors(b.autoregressive), bootstrap));
    measures[1].points.push_back(
        point_of(sizes[s], window_errors(a.autoregressive), window_errors(b.autoregressive), bootstrap));
    measures[2].points.push_back(point_of(sizes[s], in_loop_records(a, false), in_loop_records(b, false), bootstrap));
    measures[3].points.push_back(point_of(sizes[s], in_loop_records(a, true), in_loop_records(b, true), bootstrap));
  }
  return measures;
}

void write_scaling_report(const Study& study, const ScalingOptions& options,
                          const std::vector<std::vector<JobScores>>& scores, const fs::path& table, const fs::path& csv,
                          const fs::path& figure) {
  const std::vector<ScalingMeasure> measures = scaling_measures(options.sizes, scores, options.study.seed);
  const StudyMethod &set_method = study.methods()[0], &mlp_method = study.methods()[1];
  const StudyBudget& budget = options.study.budget;
  const InLoopSpec& loop = study.in_loop();
  std::ostringstream md;
  md << "# SET against the MLP as the data grows\n\n";
  if (!options.command.empty()) md << "Written by `" << options.command << "`.\n\n";
  md << "- Data: " << dataset_line(study.data()) << "; truth-driven.\n";
  md << "- Test episodes: " << study.draw().test.size() << " of them, drawn by one seeded shuffle (seed "
     << options.study.seed
     << ") and held out at every size. Each size trains on the first n episodes of the rest of that shuffle, so a "
        "smaller size's episodes are among every larger size's.\n";
  md << "- Inside a size's episodes, train's own split by episode: a share of them for validation (the best "
        "checkpoint, the plateau stop; SET "
     << set_method.config.val_fraction << ", MLP " << mlp_method.config.val_fraction
     << "), the rest for training, no test split.\n";
  md << "- Budget: the same " << budget.steps
     << " optimizer steps for every size and model (warm-up and the validation interval scaled as `train --steps` "
        "scales them)";
  if (budget.patience > 0)
    md << ", ended early after " << budget.patience << " validations in a row without an improvement over "
       << budget.min_delta << " (the plateau stop)";
  md << "; each model its config's batch (SET " << set_method.config.batch_size << " windows of "
     << set_method.config.set.context << " steps, MLP " << mlp_method.config.batch_size
     << " windows); the best validation checkpoint is scored.\n";
  md << "- SET: `" << set_method.source << "`; MLP: `" << mlp_method.source << "`.\n";
  md << "- Shadow: the checkpoint run over each test episode, reset at its start, one update per row, feeding back "
        "its own outputs (autoregressive, as at a tick); skill rows: the rows where the policy's state is Skill.\n";
  if (loop.trials > 0) {
    std::vector<std::string> files;
    for (const auto& t : loop.tasks) files.push_back("`configs/scenarios/" + t + ".json`");
    md << "- In the loop: each model driving the policy on " << loop.trials << " trials of each of "
       << join(files, ", ") << " (eval seed " << loop.seed
       << "), trial i the same scenario and episode seed for both; ticks after a fall left out.\n";
  } else {
    md << "- In the loop: not run (no trials).\n";
  }
  md << "- Intervals: 95 % percentile bootstrap, 2000 resamples, seed " << options.study.seed
     << ", over test episodes (shadow) or trials (in the loop); SET − MLP paired (one draw for both). \"SET better\": "
        "the interval lies below 0.\n\n";

  md << "## Training\n\n| episodes | rows | SET steps | SET best step | SET best val | MLP steps | MLP best step | MLP "
        "best "
        "val |\n| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (size_t s = 0; s < options.sizes.size(); ++s) {
    const JobScores &a = scores[s][0], &b = scores[s][1];
    md << "| " << options.sizes[s] << " | " << a.rows << " | " << a.steps_done << (a.plateaued ? " (plateau)" : "")
       << " | " << a.best_step << " | " << fixed(a.best_val_loss, "%.5f") << " | " << b.steps_done
       << (b.plateaued ? " (plateau)" : "") << " | " << b.best_step << " | " << fixed(b.best_val_loss, "%.5f")
       << " |\n";
  }
  const std::string set_loss = training_loss_name(set_method.config.huber_delta),
                    mlp_loss = training_loss_name(mlp_method.config.huber_delta);
  md << "\nBest val: " << (set_loss == mlp_loss ? set_loss : "SET's " + set_loss + ", the MLP's " + mlp_loss)
     << " on the size's validation episodes.\n";

  std::ostringstream out_csv;
  out_csv << "measure,episodes,target,set_rmse,set_low,set_high,mlp_rmse,mlp_low,mlp_high,difference,difference_low,"
             "difference_high,verdict,set_ticks,mlp_ticks,records\n";
  for (const auto& m : measures) {
    md << "\n## " << m.title << "\n\n";
    const bool any = std::any_of(m.points.begin(), m.points.end(), [](const ScalingPoint& p) { return p.available; });
    if (!any) {
      md << (m.name.rfind("in_loop", 0) == 0 ? "Not run: no trials.\n"
                                             : "Not available: the data has no skill rows (or no state.npy).\n");
      continue;
    }
    md << "| episodes | target | SET | MLP | SET − MLP | 95 % interval | verdict |\n| ---: | --- | ---: | ---: | ---: "
          "| "
          "--- | --- |\n";
    for (const auto& p : m.points) {
      if (!p.available) {
        md << "| " << p.size << " | all | n/a | n/a | | | no records |\n";
        for (int k = 0; k < 4; ++k)
          out_csv << m.name << "," << p.size << "," << kTargets[k] << ",,,,,,,,,,n/a," << p.set_ticks << ","
                  << p.mlp_ticks << "," << p.records << "\n";
        continue;
      }
      for (int k = 0; k < 4; ++k) {
        const Interval& i = p.difference.interval[k];
        md << "| " << p.size << " | " << kTargets[k] << " (" << kUnits[k] << ") | " << fixed(p.set_rmse[k]) << " | "
           << fixed(p.mlp_rmse[k]) << " | " << fixed(p.difference.difference[k], "%+.4f") << " | ["
           << fixed(i.lo, "%+.4f") << ", " << fixed(i.hi, "%+.4f") << "] | " << verdict_text(p.difference.verdict[k])
           << " |\n";
        out_csv << m.name << "," << p.size << "," << kTargets[k] << "," << csv_number(p.set_rmse[k]) << ","
                << csv_number(p.set_interval[k].lo) << "," << csv_number(p.set_interval[k].hi) << ","
                << csv_number(p.mlp_rmse[k]) << "," << csv_number(p.mlp_interval[k].lo) << ","
                << csv_number(p.mlp_interval[k].hi) << "," << csv_number(p.difference.difference[k]) << ","
                << csv_number(i.lo) << "," << csv_number(i.hi) << "," << verdict_name(p.difference.verdict[k]) << ","
                << p.set_ticks << "," << p.mlp_ticks << "," << p.records << "\n";
      }
    }
    if (m.name.rfind("in_loop", 0) == 0 && !m.name.ends_with("window")) {
      md << "\nFalls (SET / MLP driving):";
      for (size_t s = 0; s < options.sizes.size(); ++s) {
        int fa = 0, fb = 0;
        for (const auto& r : scores[s][0].in_loop) fa += r.falls;
        for (const auto& r : scores[s][1].in_loop) fb += r.falls;
        md << (s ? ";" : "") << " " << options.sizes[s] << " episodes " << fa << " / " << fb;
      }
      md << ".\n";
    }
  }
  md << "\n![RMSE and SET − MLP against the training episodes](" << figure.filename().string() << ")\n";

  write_text(table, md.str());
  write_text(csv, out_csv.str());
  plot_scaling(
      figure, measures,
      "SET and the MLP against the training episodes (" + std::to_string(study.draw().test.size()) + " test episodes)");
}

namespace {

using namespace figure;

// The frame of a panel whose x axis is log10 of the episodes: ticks at 1, 2 and 5 × 10^k.
struct Series {
  Colour colour;
  bool dashed;
  std::vector<double> x, y, lo, hi;
};

void draw_series(Canvas& c, const Panel& p, const Series& s) {
  cairo_t* cr = c.cr();
  c.colour(s.colour);
  cairo_set_line_width(cr, 1.5);
  const double dash[] = {6, 4};
  cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
  for (size_t i = 0; i < s.x.size(); ++i) {
    if (i == 0)
      cairo_move_to(cr, p.px(s.x[i]), p.py(s.y[i]));
    else
      cairo_line_to(cr, p.px(s.x[i]), p.py(s.y[i]));
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, dash, 0, 0);
  for (size_t i = 0; i < s.x.size(); ++i) {
    const double x = p.px(s.x[i]);
    cairo_move_to(cr, x, p.py(s.lo[i]));
    cairo_line_to(cr, x, p.py(s.hi[i]));
    cairo_move_to(cr, x - 3, p.py(s.lo[i]));
    cairo_line_to(cr, x + 3, p.py(s.lo[i]));
    cairo_move_to(cr, x - 3, p.py(s.hi[i]));
    cairo_line_to(cr, x + 3, p.py(s.hi[i]));
    cairo_stroke(cr);
    cairo_arc(cr, x, p.py(s.y[i]), 2.5, 0, 2 * M_PI);
    cairo_fill(cr);
  }
}

}  // namespace

void plot_scaling(const fs::path& file, const std::vector<ScalingMeasure>& measures, const std::string& title) {
  const ScalingMeasure* shadow = nullptr;
  const ScalingMeasure* loop = nullptr;
  for (const auto& m : measures) {
    if (m.name == "shadow") shadow = &m;
    if (m.name == "in_loop") loop = &m;
  }
  const int width = 1280, height = 640;
  Canvas c(width, height);
  cairo_set_source_rgb(c.cr(), 0, 0, 0);
  c.text(20, 24, title, 15);
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0;
  for (const auto* m : {shadow, loop})
    if (m)
      for (const auto& p : m->points) x0 = std::min(x0, std::log10(p.size)), x1 = std::max(x1, std::log10(p.size));
  if (!(x0 <= x1)) x0 = 0, x1 = 1;
  const double pad = std::max(0.1, 0.06 * (x1 - x0));
  x0 -= pad, x1 += pad;
  const double left = 70, gap = 60, top = 70, row_h = 220, row_gap = 70;
  const double panel_w = (width - left - 30 - 3 * gap) / 4;
  for (int k = 0; k < 4; ++k) {
    // Top row: each model's RMSE; bottom row: SET − MLP.
    std::vector<Series> rmse, diff;
    auto add = [&](const ScalingMeasure* m, bool dashed) {
      if (!m) return;
      Series a{palette(0), dashed, {}, {}, {}, {}}, b{palette(1), dashed, {}, {}, {}, {}},
          d{palette(dashed ? 3 : 2), dashed, {}, {}, {}, {}};
      for (const auto& p : m->points) {
        if (!p.available) continue;
        const double x = std::log10(p.size);
        a.x.push_back(x), a.y.push_back(p.set_rmse[k]), a.lo.push_back(p.set_interval[k].lo),
            a.hi.push_back(p.set_interval[k].hi);
        b.x.push_back(x), b.y.push_back(p.mlp_rmse[k]), b.lo.push_back(p.mlp_interval[k].lo),
            b.hi.push_back(p.mlp_interval[k].hi);
        d.x.push_back(x), d.y.push_back(p.difference.difference[k]);
        d.lo.push_back(p.difference.interval[k].lo), d.hi.push_back(p.difference.interval[k].hi);
      }
      if (a.x.empty()) return;
      rmse.push_back(a), rmse.push_back(b), diff.push_back(d);
    };
    add(shadow, false);
    add(loop, true);
    for (int row = 0; row < 2; ++row) {
      const std::vector<Series>& series = row == 0 ? rmse : diff;
      double lo = row == 0 ? 0 : std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
      for (const auto& s : series)
        for (size_t i = 0; i < s.x.size(); ++i) lo = std::min(lo, s.lo[i]), hi = std::max(hi, s.hi[i]);
      if (row == 1) lo = std::min(lo, 0.0), hi = std::max(hi, 0.0);
      if (!(lo <= hi)) lo = 0, hi = 1;
      widen(lo, hi);
      if (row == 0) lo = std::max(lo, 0.0);
      const Panel p{left + k * (panel_w + gap), top + row * (row_h + row_gap), panel_w, row_h, x0, x1, lo, hi};
      const std::string target = std::string(kTargets[k]) + " (" + kUnits[k] + ")";
      draw_log_x_ticks(c, p);
      p.frame(c, row == 0 ? target + " RMSE" : target + " SET - MLP", false);
      for (const auto& s : series) draw_series(c, p, s);
      cairo_set_source_rgb(c.cr(), 0, 0, 0);
      c.text(p.x + p.w / 2, p.y + p.h + 30, "training episodes", 11, true);
    }
  }
  legend(c, 20, 50,
         {{"SET", palette(0)},
          {"MLP", palette(1)},
          {"SET - MLP, shadow", palette(2)},
          {"SET - MLP, in the loop", palette(3)}});
  cairo_set_source_rgb(c.cr(), 0, 0, 0);
  c.text(700, 46, "solid: shadow, dashed: in the loop; bars: 95 % bootstrap intervals", 11);
  c.save(file);
}

}  // namespace set
