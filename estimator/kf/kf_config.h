#pragma once
// Noise and trust settings of the linear Kalman-filter baseline (configs/estimators/kf.json).
// Defaults are MIT Cheetah-Software's mini-cheetah values with CyberDog2's foot velocity noise;
// `tune --estimator kf` tunes them on validation data (docs/estimators.md, "The Kalman-filter baseline").
#include <filesystem>

namespace set {

class ConfigReader;

struct KfConfig {
  double imu_process_noise_position = 0.02;
  double imu_process_noise_velocity = 0.02;
  double foot_process_noise_position = 0.002;
  double foot_sensor_noise_position = 0.001;
  double foot_sensor_noise_velocity = 0.05;
  double foot_height_sensor_noise = 0.001;
  double trust_window = 0.2;            // stance fraction over which trust ramps up and down
  double untrusted_scale = 100.0;       // noise multiplier at zero trust: 1 + (1 - trust) * this
  double gravity_correction_gain = 0.05;  // per tick: roll/pitch pulled toward o's projected gravity
  double initial_covariance = 1.0;

  static KfConfig from_reader(ConfigReader& reader);
  static KfConfig read(const std::filesystem::path& file);  // throws ConfigError naming file and key
};

// Writes the file read() reads (through FILE.tmp, renamed), with a comment saying how it was made.
void save_kf_config(const KfConfig& c, const std::filesystem::path& file, const std::string& comment);

}  // namespace set
