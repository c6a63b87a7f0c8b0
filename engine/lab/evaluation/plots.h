#pragma once
// PNG figures of the evaluation report, drawn with Cairo: estimated-vs-true traces, per-tick error
// histograms, the Fig. 4 cross-transfer heatmap, and the skills' speed sweep. Throws
// std::runtime_error when a file cannot be written.
#include <filesystem>
#include <string>
#include <vector>

#include "engine/lab/evaluation/paper_plan.h"
#include "engine/lab/evaluation/scenario_run.h"
#include "engine/lab/evaluation/speed_sweep.h"

namespace set {

// time, then truth and each estimator's h, vx, vy, vz, then in_window and fallen.
void write_trace_csv(const std::filesystem::path& file, const Trace& trace);
// Four panels (h, vx, vy, vz) against time: the truth in black, each estimator in colour, skill
// windows shaded, ticks after a fall dimmed. The built-in none is left out.
// `shown`: the estimators drawn beside the truth (empty: every one but none); the CSV keeps them all.
void plot_trace(const std::filesystem::path& file, const Trace& trace, const std::string& title,
                const std::vector<std::string>& shown_names = {});
// The histograms the trial logs hold, summed over trials, one curve per estimator (fractions of
// ticks), four panels.
void plot_error_histograms(const std::filesystem::path& file, const std::vector<TrialLog>& logs,
                           const std::string& title);
// Two heatmaps side by side, SET and MLP: rows trained-on, columns applied-to × (h, vx, vy, vz),
// colour log10 RMSE per target, cells without data grey with the reason; SET cells that beat the
// MLP outlined in red (as in the paper).
void plot_cross_transfer(const std::filesystem::path& file, const CrossTransfer& cross);
// Success rate against the speed at the request, a line per sweep with Wilson bars, and the
// acceptance bar (a rate) dashed.
void plot_speed_sweeps(const std::filesystem::path& file, const std::vector<SpeedSweep>& sweeps, double bar);

}  // namespace set
