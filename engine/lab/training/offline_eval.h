#pragma once
// Offline scoring of an estimator on recorded episodes (docs/evaluation.md, "How estimators are scored"):
// the estimator is reset at each episode start and updated once per row, in order, and its
// output is compared with the row's truth o'.
//   Autoregressive: SET feeds back its own past outputs, as in the loop. On data collected with
//                   truth driving this is the shadow (offline-AR) score.
//   TeacherForced:  after each row SET's fed-back o' token is replaced by the truth, so its
//                   context holds true o' (the paper's absolute numbers use this mode).
// Estimators without feedback (MLP, KF) give the same numbers in both modes.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "estimator/dataset.h"
#include "estimator/estimator.h"

namespace set {

enum class FeedbackMode { Autoregressive, TeacherForced };

struct TargetRmse {
  std::array<double, 4> rmse{};  // h (m), vx, vy, vz (m/s)
  int64_t rows = 0;
};

// The IMU extension of each row as the estimators saw it (imu.npy and stance_phase.npy of a
// dataset): per row, the sample count, then samples x (gyro xyz, accel xyz), zero-padded.
struct ImuRows {
  int samples_per_row = 0;  // capacity per row
  double dt = 0.001;        // s between samples
  std::vector<float> imu;           // rows x (1 + 6 samples_per_row)
  std::vector<float> stance_phase;  // rows x 4
  bool empty() const { return imu.empty(); }
  void fill(int64_t row, ImuExtension& out) const;
  void append(const ImuExtension& in);  // one row
  int64_t rows() const { return static_cast<int64_t>(stance_phase.size()) / kNumLegs; }
  void truncate(int64_t rows);          // keeps the first rows
};
// Reads imu.npy and stance_phase.npy of a dataset directory; empty when the files are absent.
ImuRows load_imu_rows(const std::filesystem::path& dir, double dt);

// Runs the estimator over the rows of the given episodes as offline_rmse scores them (reset at each
// episode start, one update per row, the truth fed back after the row in TeacherForced mode) and
// calls visit with each row, the estimate made at it and the row's true o' (priv_dim floats). The
// rows are read one episode at a time (a dataset in memory or on disk).
void offline_estimates(Estimator& estimator, const DatasetRows& data, const std::vector<int>& episodes,
                       FeedbackMode mode, const ImuRows* imu,
                       const std::function<void(int64_t row, const Privileged& estimate, const float* truth)>& visit);

// The RMSE over the rows of the given episodes. imu may be null (then every row gets an empty
// IMU extension with stance phase 0.5: fine for SET and MLP, useless for the KF).
TargetRmse offline_rmse(Estimator& estimator, const DatasetRows& data, const std::vector<int>& episodes,
                        FeedbackMode mode, const ImuRows* imu = nullptr);

// "h 0.0042 m  vx 0.031  vy 0.024  vz 0.018 m/s"
std::string format_rmse(const TargetRmse& r);

}  // namespace set
