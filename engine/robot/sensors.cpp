#include "engine/robot/sensors.h"

#include <cmath>

namespace set {

SensorModel::SensorModel(const mjModel* m, const RobotIndex& index, const SensorConfig& config)
    : m_(m), index_(index), config_(config), fk_data_(mj_makeData(m)) {}

void SensorModel::reset(uint64_t seed, const std::array<double, 3>& gyro_bias,
                        const std::array<double, 3>& accel_bias) {
  rng_ = Rng(seed);
  gyro_bias_ = config_.enabled ? gyro_bias : std::array<double, 3>{};
  accel_bias_ = config_.enabled ? accel_bias : std::array<double, 3>{};
}

Observation SensorModel::observe(const mjData* d) {
  Observation o;
  auto& v = o.values;
  const double* gyro = d->sensordata + index_.gyro_adr;  // the imu site is aligned with the trunk
  const double* R = d->xmat + 9 * index_.trunk_body;     // body -> world, row-major
  for (int i = 0; i < 3; ++i) {
    v[Observation::kOmega + i] = gyro[i] + gyro_bias_[i] + noise(config_.omega);
    v[Observation::kGravity + i] = -R[6 + i] + noise(config_.gravity);  // Rᵀ·(0, 0, −1)
  }
  double q_measured[kNumJoints];
  for (int k = 0; k < kNumJoints; ++k) {
    q_measured[k] = d->qpos[index_.qpos_adr[k]] + noise(config_.q);
    v[Observation::kQ + k] = q_measured[k];
    v[Observation::kQd + k] = d->qvel[index_.dof_adr[k]] + noise(config_.qd);
  }
  feet_from_joints(q_measured, v.data() + Observation::kFeet);
  return o;
}

void SensorModel::sample_imu(const mjData* d, double dt, ImuExtension& imu) {
  if (imu.count >= kMaxImuSamples) return;
  double walk = std::sqrt(dt);
  for (int i = 0; i < 3; ++i) {
    if (config_.enabled) {
      gyro_bias_[i] += config_.gyro_bias_walk * walk * rng_.normal();
      accel_bias_[i] += config_.accel_bias_walk * walk * rng_.normal();
    }
    imu.gyro[imu.count][i] = d->sensordata[index_.gyro_adr + i] + gyro_bias_[i] + noise(config_.omega);
    imu.accel[imu.count][i] = d->sensordata[index_.accel_adr + i] + accel_bias_[i] + noise(config_.accel);
  }
  imu.dt = dt;
  ++imu.count;
}

void SensorModel::feet_from_joints(const double* q, double* feet_out) {
  mjData* f = fk_data_.get();
  f->qpos[0] = f->qpos[1] = f->qpos[2] = 0;  // trunk at the origin, identity orientation
  f->qpos[3] = 1;
  f->qpos[4] = f->qpos[5] = f->qpos[6] = 0;
  for (int k = 0; k < kNumJoints; ++k) f->qpos[index_.qpos_adr[k]] = q[k];
  mj_kinematics(m_, f);
  for (int leg = 0; leg < kNumLegs; ++leg)
    for (int i = 0; i < 3; ++i) feet_out[3 * leg + i] = f->site_xpos[3 * index_.foot_site[leg] + i];
}

Privileged true_privileged(const mjModel* m, const mjData* d, int trunk_body) {
  mjtNum vel[6];
  mj_objectVelocity(m, d, mjOBJ_BODY, trunk_body, vel, 0);  // (rot, lin) at the CoM, world axes
  const double* R = d->xmat + 9 * trunk_body;
  Privileged p;
  p.h = d->xipos[3 * trunk_body + 2];
  p.vx = R[0] * vel[3] + R[3] * vel[4] + R[6] * vel[5];
  p.vy = R[1] * vel[3] + R[4] * vel[4] + R[7] * vel[5];
  p.vz = R[2] * vel[3] + R[5] * vel[4] + R[8] * vel[5];
  return p;
}

}  // namespace set
