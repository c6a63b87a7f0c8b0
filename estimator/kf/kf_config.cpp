#include "estimator/kf/kf_config.h"

#include "common/config_reader.h"

namespace set {

KfConfig KfConfig::from_reader(ConfigReader& r) {
  KfConfig c;
  c.imu_process_noise_position = r.number("imu_process_noise_position", 1e-9, 1e3);
  c.imu_process_noise_velocity = r.number("imu_process_noise_velocity", 1e-9, 1e3);
  c.foot_process_noise_position = r.number("foot_process_noise_position", 1e-9, 1e3);
  c.foot_sensor_noise_position = r.number("foot_sensor_noise_position", 1e-9, 1e3);
  c.foot_sensor_noise_velocity = r.number("foot_sensor_noise_velocity", 1e-9, 1e3);
  c.foot_height_sensor_noise = r.number("foot_height_sensor_noise", 1e-9, 1e3);
  c.trust_window = r.number("trust_window", 0.01, 0.5);
  c.untrusted_scale = r.number("untrusted_scale", 0.0, 1e6);
  c.gravity_correction_gain = r.number("gravity_correction_gain", 0.0, 1.0);
  c.initial_covariance = r.number("initial_covariance", 1e-9, 1e6);
  return c;
}

KfConfig KfConfig::read(const std::filesystem::path& file) {
  ConfigReader r = ConfigReader::from_file(file);
  KfConfig c = from_reader(r);
  r.finish();
  return c;
}

}  // namespace set
