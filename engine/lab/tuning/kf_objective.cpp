#include "engine/lab/tuning/kf_objective.h"

#include <cmath>

#include "estimator/io/format_error.h"
#include "estimator/kf/kalman_filter.h"

namespace set {

namespace {
constexpr std::array<double, 4> kBar = {0.01, 0.1, 0.1, 0.1};  // h m, vx vy vz m/s
}  // namespace

KfTuningData load_kf_tuning_data(const std::filesystem::path& dir, double val_fraction, double test_fraction,
                                 uint64_t split_seed) {
  KfTuningData d;
  d.name = dir.string();
  d.dataset = load_dataset(dir);
  const auto dt = d.dataset.meta.find("imu_dt");
  d.imu = load_imu_rows(dir, dt != d.dataset.meta.end() && dt->is_number() ? dt->get<double>() : 0.001);
  if (d.imu.empty() || d.imu.rows() != d.dataset.rows())
    throw FormatError(dir.string() +
                      ": no IMU extension for every row (imu.npy, stance_phase.npy): the KF needs it; "
                      "collect the dataset with collect --imu");
  d.episodes = split_by_episode(d.dataset, val_fraction, test_fraction, split_seed).val;
  if (d.episodes.empty()) throw FormatError(dir.string() + ": too few episodes for a validation split");
  return d;
}

KfScore score_kf(const KfConfig& config, const std::vector<KfTuningData>& data) {
  KfScore s;
  for (const auto& d : data) {
    KalmanFilterEstimator kf(config);
    TargetRmse r = offline_rmse(kf, d.dataset, d.episodes, FeedbackMode::Autoregressive, &d.imu);
    for (int k = 0; k < 4; ++k) s.cost += std::isfinite(r.rmse[k]) ? r.rmse[k] / kBar[k] : 1e6;
    s.per_dataset.push_back(r);
  }
  return s;
}

std::vector<double> kf_vector(const KfConfig& c) {
  return {std::log10(c.imu_process_noise_position), std::log10(c.imu_process_noise_velocity),
          std::log10(c.foot_process_noise_position), std::log10(c.foot_sensor_noise_position),
          std::log10(c.foot_sensor_noise_velocity),  std::log10(c.foot_height_sensor_noise),
          std::log10(c.untrusted_scale),             c.trust_window,
          c.gravity_correction_gain};
}

KfConfig kf_from_vector(const KfConfig& base, const std::vector<double>& x) {
  KfConfig c = base;
  c.imu_process_noise_position = std::pow(10.0, x[0]);
  c.imu_process_noise_velocity = std::pow(10.0, x[1]);
  c.foot_process_noise_position = std::pow(10.0, x[2]);
  c.foot_sensor_noise_position = std::pow(10.0, x[3]);
  c.foot_sensor_noise_velocity = std::pow(10.0, x[4]);
  c.foot_height_sensor_noise = std::pow(10.0, x[5]);
  c.untrusted_scale = std::pow(10.0, x[6]);
  c.trust_window = x[7];
  c.gravity_correction_gain = x[8];
  return c;
}

std::vector<std::array<double, 2>> kf_bounds() {
  return {{-5, 1}, {-5, 1}, {-6, 0}, {-6, 0}, {-4, 1}, {-6, 0}, {0, 4}, {0.02, 0.45}, {0.0, 0.5}};
}

}  // namespace set
