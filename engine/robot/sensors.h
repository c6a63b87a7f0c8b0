#pragma once
// The sensor model: o (47) from the simulator's state with configs/sensors.json's noise, and the IMU
// extension's physics-rate samples. Feet positions come from forward kinematics of the noisy q.
#include <array>

#include <mujoco/mujoco.h>

#include "common/random.h"
#include "engine/robot/config.h"
#include "engine/robot/robot.h"
#include "estimator/types.h"

namespace set {

class SensorModel {
 public:
  SensorModel(const mjModel* m, const RobotIndex& index, const SensorConfig& config);
  // New episode: initial biases drawn by the caller (domain randomization), fresh noise stream.
  void reset(uint64_t seed, const std::array<double, 3>& gyro_bias, const std::array<double, 3>& accel_bias);

  // o without the command (cmd entries are zero; the episode fills them). d must have valid
  // position and velocity stages (after mj_step1 or mj_forward).
  Observation observe(const mjData* d);
  // One physics-rate IMU sample (gyro, accelerometer) appended to imu; advances the bias walks.
  void sample_imu(const mjData* d, double dt, ImuExtension& imu);

  // Feet positions relative to the trunk in the body frame for joint angles q (12), by
  // MuJoCo's forward kinematics on a private mjData. Writes 12 values.
  void feet_from_joints(const double* q, double* feet_out);

  // The noise stream and the bias walks, for checkpoints that resume an episode bit-identically.
  struct State {
    uint64_t rng = 0;
    std::array<double, 3> gyro_bias{}, accel_bias{};
  };
  State state() const { return {rng_.state(), gyro_bias_, accel_bias_}; }
  void set_state(const State& s) {
    rng_.set_state(s.rng);
    gyro_bias_ = s.gyro_bias;
    accel_bias_ = s.accel_bias;
  }

 private:
  double noise(double scale) { return config_.enabled ? rng_.symmetric(scale) : 0.0; }
  const mjModel* m_;
  RobotIndex index_;
  SensorConfig config_;
  DataPtr fk_data_;
  Rng rng_;
  std::array<double, 3> gyro_bias_{}, accel_bias_{};
};

// o' from the simulator's truth: h = world z of the trunk CoM, v = Rᵀ · trunk-CoM velocity.
Privileged true_privileged(const mjModel* m, const mjData* d, int trunk_body);

}  // namespace set
