#pragma once
// A learned policy's training (the paper's Fig. 3) as a PNG: per run, the mean episode return and
// the vx and vy tracking RMSE against the environment steps, three panels, a line per run.
#include <filesystem>
#include <string>
#include <vector>

namespace set {

struct TrainingCurve {
  std::string name;
  std::vector<double> steps, mean_return, vx_rmse, vy_rmse;  // one entry per iteration
};
void plot_training_curves(const std::filesystem::path& file, const std::vector<TrainingCurve>& curves,
                          const std::string& title);

}  // namespace set
