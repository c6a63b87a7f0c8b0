#include "estimator/kf/kf_config.h"

#include <fstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "common/config_reader.h"

namespace set {

KfConfig KfConfig::from_reader(ConfigReader& r) {
  KfConfig c;
  r.read("imu_process_noise_position", c.imu_process_noise_position, 1e-9, 1e3);
  r.read("imu_process_noise_velocity", c.imu_process_noise_velocity, 1e-9, 1e3);
  r.read("foot_process_noise_position", c.foot_process_noise_position, 1e-9, 1e3);
  r.read("foot_sensor_noise_position", c.foot_sensor_noise_position, 1e-9, 1e3);
  r.read("foot_sensor_noise_velocity", c.foot_sensor_noise_velocity, 1e-9, 1e3);
  r.read("foot_height_sensor_noise", c.foot_height_sensor_noise, 1e-9, 1e3);
  r.read("trust_window", c.trust_window, 0.01, 0.5);
  r.read("untrusted_scale", c.untrusted_scale, 0.0, 1e6);
  r.read("gravity_correction_gain", c.gravity_correction_gain, 0.0, 1.0);
  r.read("initial_covariance", c.initial_covariance, 1e-9, 1e6);
  return c;
}

KfConfig KfConfig::read(const std::filesystem::path& file) {
  ConfigReader r = ConfigReader::from_file(file);
  KfConfig c = from_reader(r);
  r.finish();
  return c;
}

void save_kf_config(const KfConfig& c, const std::filesystem::path& file, const std::string& comment) {
  nlohmann::ordered_json j;
  j["_comment"] = comment;
  j["imu_process_noise_position"] = c.imu_process_noise_position;
  j["imu_process_noise_velocity"] = c.imu_process_noise_velocity;
  j["foot_process_noise_position"] = c.foot_process_noise_position;
  j["foot_sensor_noise_position"] = c.foot_sensor_noise_position;
  j["foot_sensor_noise_velocity"] = c.foot_sensor_noise_velocity;
  j["foot_height_sensor_noise"] = c.foot_height_sensor_noise;
  j["trust_window"] = c.trust_window;
  j["untrusted_scale"] = c.untrusted_scale;
  j["gravity_correction_gain"] = c.gravity_correction_gain;
  j["initial_covariance"] = c.initial_covariance;
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, file);
}

}  // namespace set
