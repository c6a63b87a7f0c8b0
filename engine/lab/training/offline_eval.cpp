#include "engine/lab/training/offline_eval.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "estimator/io/npy.h"

namespace set {

void ImuRows::fill(int64_t row, ImuExtension& out) const {
  const int stride = 1 + 6 * samples_per_row;
  const float* r = imu.data() + row * stride;
  out.dt = dt;
  out.count = std::min(static_cast<int>(r[0]), std::min(samples_per_row, kMaxImuSamples));
  for (int s = 0; s < out.count; ++s)
    for (int k = 0; k < 3; ++k) {
      out.gyro[s][k] = r[1 + 6 * s + k];
      out.accel[s][k] = r[1 + 6 * s + 3 + k];
    }
  for (int l = 0; l < kNumLegs; ++l) out.stance_phase[l] = stance_phase[row * kNumLegs + l];
}

void ImuRows::append(const ImuExtension& in) {
  const int count = std::min(in.count, samples_per_row);
  const size_t at = imu.size();
  imu.resize(at + 1 + 6 * samples_per_row, 0.f);
  imu[at] = static_cast<float>(count);
  for (int s = 0; s < count; ++s)
    for (int k = 0; k < 3; ++k) {
      imu[at + 1 + 6 * s + k] = static_cast<float>(in.gyro[s][k]);
      imu[at + 1 + 6 * s + 3 + k] = static_cast<float>(in.accel[s][k]);
    }
  for (int l = 0; l < kNumLegs; ++l) stance_phase.push_back(static_cast<float>(in.stance_phase[l]));
}

void ImuRows::truncate(int64_t n) {
  if (n >= rows()) return;
  imu.resize(static_cast<size_t>(n) * (1 + 6 * samples_per_row));
  stance_phase.resize(static_cast<size_t>(n) * kNumLegs);
}

ImuRows load_imu_rows(const std::filesystem::path& dir, double dt) {
  ImuRows rows;
  rows.dt = dt;
  std::error_code ec;
  if (!std::filesystem::exists(dir / "imu.npy", ec)) return rows;
  NpyMatrix imu = read_npy_matrix(dir / "imu.npy");
  NpyMatrix stance = read_npy_matrix(dir / "stance_phase.npy", kNumLegs);
  if ((imu.cols - 1) % 6 != 0 || imu.cols < 7)
    throw FormatError((dir / "imu.npy").string() + ": width " + std::to_string(imu.cols) + " is not 1 + 6 k");
  if (stance.rows != imu.rows)
    throw FormatError(dir.string() + ": imu.npy has " + std::to_string(imu.rows) + " rows, stance_phase.npy " +
                      std::to_string(stance.rows));
  rows.samples_per_row = static_cast<int>((imu.cols - 1) / 6);
  rows.imu = std::move(imu.values);
  rows.stance_phase = std::move(stance.values);
  return rows;
}

void offline_estimates(Estimator& estimator, const DatasetRows& data, const std::vector<int>& episodes,
                       FeedbackMode mode, const ImuRows* imu,
                       const std::function<void(int64_t row, const Privileged& estimate, const float* truth)>& visit) {
  if (data.obs_dim != kObsDim || data.priv_dim != kPrivDim)
    throw std::invalid_argument("offline_rmse: the dataset has obs_dim " + std::to_string(data.obs_dim) +
                                " and priv_dim " + std::to_string(data.priv_dim));
  if (imu && !imu->empty() && static_cast<int64_t>(imu->stance_phase.size()) != data.rows() * kNumLegs)
    throw std::invalid_argument("offline_rmse: the IMU rows do not match the dataset's rows");
  TeacherForcing* forcing = estimator.teacher_forcing();
  Observation o;
  ImuExtension ext;
  ext.stance_phase = {0.5, 0.5, 0.5, 0.5};
  std::vector<float> obs_rows, priv_rows;
  for (int e : episodes) {
    estimator.reset();
    const int64_t begin = data.episode_begin(e), n = data.episode_length(e);
    obs_rows.resize(static_cast<size_t>(n) * kObsDim);
    priv_rows.resize(static_cast<size_t>(n) * kPrivDim);
    data.read_rows(begin, n, obs_rows.data(), priv_rows.data());
    for (int64_t r = begin; r < begin + n; ++r) {
      const float* obs = &obs_rows[(r - begin) * kObsDim];
      for (int k = 0; k < kObsDim; ++k) o.values[k] = obs[k];
      if (imu && !imu->empty()) imu->fill(r, ext);
      const float* p = &priv_rows[(r - begin) * kPrivDim];
      visit(r, estimator.update(o, ext), p);
      if (mode == FeedbackMode::TeacherForced && forcing) forcing->replace_last_feedback(Privileged{p[0], p[1], p[2], p[3]});
    }
  }
}

TargetRmse offline_rmse(Estimator& estimator, const DatasetRows& data, const std::vector<int>& episodes,
                        FeedbackMode mode, const ImuRows* imu) {
  TargetRmse result;
  std::array<double, 4> sq{};
  offline_estimates(estimator, data, episodes, mode, imu, [&](int64_t, const Privileged& estimate, const float* p) {
    const auto a = estimate.as_array();
    for (int k = 0; k < kPrivDim; ++k) sq[k] += (a[k] - p[k]) * (a[k] - p[k]);
    ++result.rows;
  });
  for (int k = 0; k < kPrivDim; ++k) result.rmse[k] = result.rows ? std::sqrt(sq[k] / result.rows) : 0.0;
  return result;
}

std::string format_rmse(const TargetRmse& r) {
  char text[128];
  std::snprintf(text, sizeof text, "h %.4f m  vx %.4f  vy %.4f  vz %.4f m/s", r.rmse[0], r.rmse[1], r.rmse[2], r.rmse[3]);
  return text;
}

}  // namespace set
