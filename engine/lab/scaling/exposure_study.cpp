#include "engine/lab/scaling/exposure_study.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/text.h"
#include "engine/lab/scaling/study_text.h"
#include "estimator/observation_names.h"
#include "engine/lab/evaluation/bootstrap.h"

namespace set {

namespace fs = std::filesystem;

namespace {

using study_text::csv_number;
using study_text::fixed;
using study_text::kUnits;
using study_text::rmse_of;
using study_text::write_text;
const std::array<std::string, kPrivDim>& kTargets = privileged_names();

StudyMethod method(const std::string& name, const std::string& label, const std::string& model, const std::string& file,
                   const fs::path& root, const StudyBudget& budget) {
  return study_method(name, label, model, root / "configs" / "training" / file, root, budget);
}

}  // namespace

std::vector<StudyMethod> exposure_methods(const fs::path& root, const StudyBudget& budget) {
  std::vector<StudyMethod> methods;
  for (double noise : {0.0, 0.1, 0.3, 1.0}) {
    char name[32], label[64];
    std::snprintf(name, sizeof name, "set-noise-%g", noise);
    std::snprintf(label, sizeof label, "SET, feedback noise %g", noise);
    StudyMethod m = method(name, label, "set", "set.json", root, budget);
    m.config.feedback_noise_std = noise;
    m.change = "`feedback_noise_std` " + fixed(noise, "%g");
    methods.push_back(m);
  }
  methods.push_back(method("set-unroll", "SET unrolled", "set", "set-unroll.json", root, budget));
  methods.push_back(method("set-nofeedback", "SET without feedback", "set", "set-nofeedback.json", root, budget));
  methods.push_back(method("set-tf", "set-tf (purely teacher-forced)", "set-tf", "set-tf.json", root, budget));
  methods.push_back(method("mlp", "MLP", "mlp", "mlp.json", root, budget));
  return methods;
}

ExposureResult run_exposure_study(const ExposureOptions& options) {
  StudyOptions study_options = options.study;
  study_options.in_loop.trials = 0;
  study_options.in_loop.tasks.clear();
  const std::vector<StudyMethod> methods = exposure_methods(study_options.root, study_options.budget);
  Study study(study_options, methods, {{"study", "exposure"}});
  const int episodes = options.episodes > 0 ? options.episodes : static_cast<int>(study.draw().pool.size());
  study.check_sizes({episodes});
  std::vector<std::vector<JobScores>> scores;
  ExposureResult result;
  result.finished = study.run({episodes}, scores);
  result.jobs_run = study.jobs_run();
  if (!result.finished) return result;

  BootstrapOptions bootstrap;
  bootstrap.seed = study_options.seed;
  std::ostringstream md, csv;
  md << "# Exposure bias: teacher-forced against autoregressive error\n\n";
  if (!options.command.empty()) md << "Written by `" << options.command << "`.\n\n";
  std::vector<std::string> data;
  for (const auto& s : study.data().sources)
    data.push_back("`" + s.dir.generic_string() + "` (" + s.hash + ", " + std::to_string(s.episodes) + " episodes)");
  md << "- Data: " << join(data, ", ") << "; every method trains on the same " << episodes
     << " episodes (the first of a seeded shuffle, seed " << study_options.seed << ") and is scored on the same "
     << study.draw().test.size() << " held-out test episodes.\n";
  md << "- Budget: the same " << study_options.budget.steps << " optimizer steps for every method";
  if (study_options.budget.patience > 0)
    md << ", ended early after " << study_options.budget.patience
       << " validations in a row without an improvement over " << study_options.budget.min_delta
       << " (the plateau stop)";
  md << "; the best validation checkpoint is scored.\n";
  md << "- TF: teacher-forced, the true o' fed back after each row; AR: autoregressive, the model's own outputs fed "
        "back, as at a tick (the shadow score). Gap: AR − TF, with a paired 95 % percentile bootstrap interval over "
        "the test episodes (2000 resamples, seed "
     << study_options.seed << "). The MLP feeds nothing back: one number.\n\n";
  md << "| method | config | steps | best val |\n| --- | --- | ---: | ---: |\n";
  for (size_t m = 0; m < methods.size(); ++m) {
    const JobScores& j = scores[0][m];
    md << "| " << methods[m].label << " | `" << methods[m].source << "`"
       << (methods[m].change.empty() ? "" : ", " + methods[m].change) << " | " << j.steps_done
       << (j.plateaued ? " (plateau)" : "") << " | " << fixed(j.best_val_loss, "%.5f") << " |\n";
  }
  for (size_t m = 0; m < methods.size(); ++m)
    for (const auto& other : methods)
      if (!scores[0][m].shared_with.empty() && other.name == scores[0][m].shared_with)
        md << "\n"
           << methods[m].label << " and " << other.label << " are one training: their model and config are the same.\n";

  csv << "method,rows,target,teacher_forced,autoregressive,gap,gap_low,gap_high,window_teacher_forced,"
         "window_autoregressive,window_gap,window_gap_low,window_gap_high,ticks,window_ticks\n";
  const bool windows = study.has_skill_rows();
  for (int k = 0; k < 4; ++k) {
    md << "\n## " << kTargets[k] << " (" << kUnits[k] << ")\n\n| method | TF | AR | AR − TF | 95 % interval |";
    if (windows) md << " skill rows TF | AR | AR − TF | 95 % interval |";
    md << "\n| --- | ---: | ---: | ---: | --- |" << (windows ? " ---: | ---: | ---: | --- |" : "") << "\n";
    for (size_t m = 0; m < methods.size(); ++m) {
      const JobScores& j = scores[0][m];
      const bool feeds_back = methods[m].model != "mlp" && methods[m].config.set.feedback;
      md << "| " << methods[m].label;
      csv << methods[m].name << "," << j.rows << "," << kTargets[k];
      for (bool window : {false, true}) {
        if (window && !windows) {
          csv << ",,,,,";
          continue;
        }
        const auto tf = window ? window_errors(j.teacher_forced) : whole_errors(j.teacher_forced);
        const auto ar = window ? window_errors(j.autoregressive) : whole_errors(j.autoregressive);
        const double t = rmse_of(tf)[k], a = rmse_of(ar)[k];
        const PairedDifference gap = paired_rmse_difference(ar, tf, bootstrap);
        if (feeds_back)
          md << " | " << fixed(t) << " | " << fixed(a) << " | " << fixed(gap.difference[k], "%+.4f") << " | ["
             << fixed(gap.interval[k].lo, "%+.4f") << ", " << fixed(gap.interval[k].hi, "%+.4f") << "]";
        else
          md << " | " << fixed(a) << " | " << fixed(a) << " | — | ("
             << (methods[m].model == "mlp" ? "no feedback" : "nothing fed back") << ")";
        csv << "," << csv_number(t) << "," << csv_number(a) << "," << csv_number(gap.difference[k]) << ","
            << csv_number(gap.interval[k].lo) << "," << csv_number(gap.interval[k].hi);
      }
      int64_t ticks = 0, window_ticks = 0;
      for (const auto& e : j.autoregressive) ticks += e.whole.ticks, window_ticks += e.window.ticks;
      md << " |\n";
      csv << "," << ticks << "," << window_ticks << "\n";
    }
  }
  result.table = options.study.out / "exposure.md";
  result.csv = options.study.out / "exposure.csv";
  write_text(result.table, md.str());
  write_text(result.csv, csv.str());
  return result;
}

}  // namespace set
