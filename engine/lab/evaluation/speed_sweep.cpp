#include "engine/lab/evaluation/speed_sweep.h"

#include <cstdio>
#include <sstream>

#include "common/random.h"
#include "engine/lab/evaluation/wilson.h"

namespace set {

SpeedSweep run_speed_sweep(const TrialSetup& setup, Skill skill, const std::vector<double>& speeds, int trials,
                           uint64_t seed, int threads, bool progress) {
  SpeedSweep sweep;
  sweep.skill = skill_name(skill);
  sweep.estimator = setup.estimator;
  const int n = static_cast<int>(speeds.size()) * trials;
  const auto results = run_trials<SkillTrialResult>(
      n, threads, progress, sweep.skill + " at " + std::to_string(speeds.size()) + " speeds (" + setup.estimator + ")",
      [&](int i) {
        return run_skill_trial(setup, skill, derive_seed("eval-speeds-" + sweep.skill, seed, i % trials),
                               speeds[i / trials]);
      });
  for (size_t s = 0; s < speeds.size(); ++s) {
    SpeedCell cell;
    cell.speed = speeds[s];
    cell.trials = trials;
    for (int i = 0; i < trials; ++i) {
      const SkillTrialResult& r = results[s * trials + i];
      cell.refused += !r.accepted;
      cell.successes += r.success;
    }
    cell.success_ci = wilson_interval(cell.successes, cell.trials);
    sweep.cells.push_back(cell);
  }
  return sweep;
}

std::string format_speed_sweeps(const std::vector<SpeedSweep>& sweeps) {
  std::ostringstream out;
  out << "| speed at the request |";
  for (const auto& s : sweeps) out << " " << s.skill << " (" << s.estimator << ") |";
  out << "\n| --- |";
  for (size_t i = 0; i < sweeps.size(); ++i) out << " --- |";
  out << "\n";
  const size_t rows = sweeps.empty() ? 0 : sweeps[0].cells.size();
  char text[160];
  for (size_t row = 0; row < rows; ++row) {
    std::snprintf(text, sizeof text, "| %.2f m/s |", sweeps[0].cells[row].speed);
    out << text;
    for (const auto& s : sweeps) {
      const SpeedCell& c = s.cells[row];
      std::snprintf(text, sizeof text, " %d / %d [%.2f, %.2f]%s |", c.successes, c.trials, c.success_ci[0],
                    c.success_ci[1], c.refused ? (", " + std::to_string(c.refused) + " refused").c_str() : "");
      out << text;
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace set
