#pragma once
// Stride-averaged velocity tracking error (docs/policy.md, "Measuring it"): the true body velocity and yaw
// rate averaged over one gait period, against the command, accumulated at estimator ticks.
#include <algorithm>
#include <array>
#include <cmath>
#include <deque>

#include "engine/robot/sim.h"
#include "engine/policy/command.h"
#include "engine/policy/policy_config.h"

namespace set {

// Estimator ticks in one gait period: the window every tracking average is taken over.
inline int stride_ticks(const LocomotionConfig& locomotion, int estimator_hz) {
  return std::max(1, static_cast<int>(std::lround(locomotion.gait_period * estimator_hz)));
}

inline double true_yaw_rate(const Sim& sim) {  // body-frame ω_z from the noise-free gyro
  return sim.data()->sensordata[sim.index().gyro_adr + 2];
}

class TrackingMeter {
 public:
  explicit TrackingMeter(int window) : window_(std::max(1, window)) {}
  void restart() { samples_.clear(); }
  void add(const Sim& sim, const Command& c, bool counted) {
    auto truth = sim.truth();
    samples_.push_back({truth.vx, truth.vy, true_yaw_rate(sim)});
    if (static_cast<int>(samples_.size()) > window_) samples_.pop_front();
    if (!counted || static_cast<int>(samples_.size()) < window_) return;
    std::array<double, 3> mean{};
    for (const auto& s : samples_)
      for (int i = 0; i < 3; ++i) mean[i] += s[i] / window_;
    const double target[3] = {c.vx, c.vy, c.yaw_rate};
    for (int i = 0; i < 3; ++i) sum_[i] += (mean[i] - target[i]) * (mean[i] - target[i]);
    ++count_;
  }
  double rmse(int i) const { return count_ ? std::sqrt(sum_[i] / count_) : 0.0; }
  const std::array<double, 3>& squared_sums() const { return sum_; }  // vx, vy, yaw rate
  long count() const { return count_; }
  // Writes the three RMSEs into any result with rmse_vx, rmse_vy and rmse_yaw.
  template <typename Result>
  void report(Result& result) const {
    result.rmse_vx = rmse(0);
    result.rmse_vy = rmse(1);
    result.rmse_yaw = rmse(2);
  }

 private:
  int window_;
  std::deque<std::array<double, 3>> samples_;
  std::array<double, 3> sum_{};
  long count_ = 0;
};

}  // namespace set
