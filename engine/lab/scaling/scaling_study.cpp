#include "engine/lab/scaling/scaling_study.h"

#include <stdexcept>

#include "engine/lab/scaling/scaling_report.h"
#include "estimator/train/train_config.h"

namespace set {

namespace fs = std::filesystem;

std::vector<StudyMethod> scaling_methods(const ScalingOptions& o) {
  const fs::path dir = o.study.root / "configs" / "training";
  const fs::path set_file = o.set_config.empty() ? dir / "set.json" : o.set_config;
  const fs::path mlp_file = o.mlp_config.empty() ? dir / "mlp.json" : o.mlp_config;
  std::vector<StudyMethod> methods = {study_method("set", "SET", "set", set_file, o.study.root, o.study.budget),
                                      study_method("mlp", "MLP", "mlp", mlp_file, o.study.root, o.study.budget)};
  if (methods[0].config.model != "set")
    throw std::invalid_argument(set_file.string() + ": model is '" + methods[0].config.model + "', SET needs 'set'");
  if (methods[1].config.model != "mlp")
    throw std::invalid_argument(mlp_file.string() + ": model is '" + methods[1].config.model +
                                "', the MLP needs 'mlp'");
  return methods;
}

ScalingResult run_scaling_study(const ScalingOptions& options) {
  if (options.sizes.empty()) throw std::invalid_argument("no size given");
  for (size_t i = 1; i < options.sizes.size(); ++i)
    if (options.sizes[i] <= options.sizes[i - 1])
      throw std::invalid_argument("sizes must ascend, each once (got " + std::to_string(options.sizes[i - 1]) +
                                  " before " + std::to_string(options.sizes[i]) + ")");
  Study study(options.study, scaling_methods(options), {{"study", "scaling"}});
  study.check_sizes(options.sizes);
  std::vector<std::vector<JobScores>> scores;
  ScalingResult result;
  result.finished = study.run(options.sizes, scores);
  result.jobs_run = study.jobs_run();
  if (!result.finished) return result;
  result.table = options.study.out / "scaling.md";
  result.csv = options.study.out / "scaling.csv";
  result.figure = options.study.out / "scaling.png";
  write_scaling_report(study, options, scores, result.table, result.csv, result.figure);
  return result;
}

}  // namespace set
