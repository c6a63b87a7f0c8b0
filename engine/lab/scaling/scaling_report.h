#pragma once
// What the scaling study writes: scaling.md (the settings, the training of each job, and per
// measure, size and target SET's and the MLP's RMSE with SET − MLP and its paired 95 % bootstrap
// interval), scaling.csv (the same rows) and scaling.png (RMSE and SET − MLP against the training
// episodes on a log axis, a panel per target). Every number is a function of the jobs' scores.
#include <filesystem>
#include <string>
#include <vector>

#include "engine/lab/evaluation/bootstrap.h"
#include "engine/lab/scaling/scaling_study.h"

namespace set {

// One measure at one size: SET's and the MLP's records (test episodes or trials) and their comparison.
struct ScalingPoint {
  int size = 0;
  bool available = false;  // false: no records (no skill rows, no trials)
  std::array<double, 4> set_rmse{}, mlp_rmse{};
  std::array<Interval, 4> set_interval, mlp_interval;
  PairedDifference difference;  // SET − MLP
  int64_t set_ticks = 0, mlp_ticks = 0;
  int records = 0;
};

struct ScalingMeasure {
  std::string name;                  // in the CSV: shadow, shadow_window, in_loop, in_loop_window
  std::string title;                 // in the table
  std::vector<ScalingPoint> points;  // one per size
};

// scores[size][0] is SET's, scores[size][1] the MLP's.
std::vector<ScalingMeasure> scaling_measures(const std::vector<int>& sizes,
                                             const std::vector<std::vector<JobScores>>& scores, uint64_t seed);

void write_scaling_report(const Study& study, const ScalingOptions& options,
                          const std::vector<std::vector<JobScores>>& scores, const std::filesystem::path& table,
                          const std::filesystem::path& csv, const std::filesystem::path& figure);

// The figure alone (scaling.png): the whole-episode measures, shadow and in the loop.
void plot_scaling(const std::filesystem::path& file, const std::vector<ScalingMeasure>& measures,
                  const std::string& title);

}  // namespace set
