#pragma once
// The classical baseline: MIT Cheetah-Software's linear Kalman filter (LinearKFPositionVelocityEstimator).
//   state (18, world frame): trunk-origin position p, velocity v, four foot-centre positions
//   predict at every physics-rate IMU sample: p += v dt + a dt^2 / 2, v += a dt, a = R f + g
//   update at every tick from leg kinematics of the measured q, q-dot (28 rows):
//     foot position relative to the trunk  R p_rel = p_foot - p
//     trunk velocity from each leg          -R (w x p_rel + J q-dot) = v     (blended by trust)
//     foot-centre height                    p_foot,z = foot radius          (blended by trust)
// Stance trust comes from the policy's planned stance phase (ImuExtension::stance_phase): it
// ramps over the first and last trust_window of stance and is 0 in swing (-1); untrusted rows get
// noise x (1 + (1 - trust) untrusted_scale). A standing leg should report phase 0.5.
// Orientation is not in the filter state: it is integrated from the gyro samples and its roll and
// pitch pulled toward o's projected gravity (yaw is unobservable, and irrelevant to the outputs).
// Output: h of the trunk CoM and the CoM velocity in the trunk frame. The accelerometer is taken
// to sit at the trunk origin.
#include <string>

#include <Eigen/Dense>

#include "estimator/estimator.h"
#include "estimator/kf/kf_config.h"

namespace set {

class KalmanFilterEstimator : public Estimator {
 public:
  explicit KalmanFilterEstimator(const KfConfig& config = {}, std::string name = "kf");
  void reset() override { initialized_ = false; }
  Privileged update(const Observation& o, const ImuExtension& imu) override;
  std::string_view name() const override { return name_; }

  // For tests and plots: orientation (body to world) and state.
  const Eigen::Matrix3d& orientation() const { return R_; }
  const Eigen::Matrix<double, 18, 1>& state() const { return x_; }

  static double stance_trust(double phase, double window);

 private:
  void initialize(const Observation& o);
  void predict(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, double dt);

  KfConfig config_;
  std::string name_;
  bool initialized_ = false;
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 18, 1> x_ = Eigen::Matrix<double, 18, 1>::Zero();
  Eigen::Matrix<double, 18, 18> P_ = Eigen::Matrix<double, 18, 18>::Identity();
  std::array<double, 4> trust_{};
};

}  // namespace set
