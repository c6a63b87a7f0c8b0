#pragma once
// What the robot and the simulation are: constant after loading (configs/*.json).
#include <array>
#include <filesystem>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace set {

struct RobotConfig {
  std::string model = "assets/scene.xml";  // relative to the project root
  double torque_limit = 12.0;              // N·m, every joint, shared by every skill
  double speed_full_torque = 11.52;        // rad/s: full motoring torque below this speed
  double speed_zero_torque = 30.997;       // rad/s: motoring torque falls linearly to 0 here
  std::array<double, 3> stand_pose{0.0, 0.8, -1.5};  // abad, hip, knee (rad), every leg
  std::array<double, 3> default_kp{60, 80, 60};      // N·m/rad
  std::array<double, 3> default_kd{2.5, 2.0, 1.5};   // N·m·s/rad
};

struct SimConfig {
  int physics_hz = 1000;
  int policy_hz = 500;
  int estimator_hz = 50;
  double divergence_speed = 200.0;  // |qvel| above this marks the episode diverged
  int physics_per_policy() const { return physics_hz / policy_hz; }
  int policy_per_estimator() const { return policy_hz / estimator_hz; }
};

struct SensorConfig {
  bool enabled = true;
  double omega = 0.2, gravity = 0.05, q = 0.01, qd = 1.5, accel = 0.5;  // uniform ±scale
  double gyro_bias_walk = 0.002, accel_bias_walk = 0.02;                // per sqrt(s)
};

struct RandomizationConfig {
  bool enabled = true;
  std::array<double, 2> friction{0.4, 1.0};
  std::array<double, 2> payload_mass{0.0, 1.0};  // kg, on the trunk
  double payload_com_shift = 0.02;               // m, ± on each axis
  std::array<double, 2> motor_strength{0.9, 1.1};
  std::array<double, 2> pd_gain_scale{0.9, 1.1};
  double gyro_bias = 0.02, accel_bias = 0.1;     // initial IMU bias, ± per axis
};

// Each loader reads one file and throws ConfigError naming the file and key on any bad,
// missing or unknown key.
RobotConfig load_robot_config(const std::filesystem::path& file);
SimConfig load_sim_config(const std::filesystem::path& file);
SensorConfig load_sensor_config(const std::filesystem::path& file);
RandomizationConfig load_randomization_config(const std::filesystem::path& file);
// The sensor noise as configs/sensors.json gives it (datasets record it).
nlohmann::json sensor_config_json(const SensorConfig& config);

struct EngineConfig {
  std::filesystem::path root;
  RobotConfig robot;
  SimConfig sim;
  SensorConfig sensors;
  RandomizationConfig randomization;
};
// Loads configs/{robot,sim,sensors,randomization}.json under root. robot_file overrides
// configs/robot.json (a second robot config, e.g. a higher torque limit).
EngineConfig load_engine_config(const std::filesystem::path& root, const std::filesystem::path& robot_file = {});

}  // namespace set
