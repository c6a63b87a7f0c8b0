#pragma once
// Tuning the Kalman-filter baseline on validation data (`tune --estimator kf`): its noise and trust settings
// scored by the offline (shadow) RMSE on the validation episodes of truth-driven datasets, each
// target in units of the estimator bars (h / 10 mm, each velocity axis / 0.1 m/s), summed over
// targets and datasets. Lower is better. The split is the training split (split_by_episode with
// the training configs' fractions and split seed), so no test episode is seen.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/lab/training/offline_eval.h"
#include "estimator/dataset.h"
#include "estimator/kf/kf_config.h"

namespace set {

struct KfTuningData {
  std::string name;           // the directory, for reports
  Dataset dataset;
  ImuRows imu;
  std::vector<int> episodes;  // the validation episodes
};

// Throws FormatError for a dataset without the IMU extension (imu.npy, stance_phase.npy).
KfTuningData load_kf_tuning_data(const std::filesystem::path& dir, double val_fraction = 0.1,
                                 double test_fraction = 0.1, uint64_t split_seed = 1);

struct KfScore {
  double cost = 0;                      // Σ over datasets and targets of RMSE / bar
  std::vector<TargetRmse> per_dataset;  // in the order given
};
KfScore score_kf(const KfConfig& config, const std::vector<KfTuningData>& data);

// The tuned parameters as a search vector: the six noise values and the untrusted scale as log10,
// the trust window and the gravity-correction gain as they are. initial_covariance is not tuned.
std::vector<double> kf_vector(const KfConfig& c);
KfConfig kf_from_vector(const KfConfig& base, const std::vector<double>& x);
std::vector<std::array<double, 2>> kf_bounds();

}  // namespace set
