#include "engine/robot/config.h"

#include "common/config_reader.h"
#include "common/config_writer.h"

namespace set {

namespace {
std::array<double, 2> range(ConfigReader& r, const std::string& key, double lo, double hi) {
  auto v = r.numbers<2>(key, lo, hi);
  if (v[0] > v[1]) r.fail(key, "the lower bound exceeds the upper bound");
  return v;
}
}  // namespace

RobotConfig load_robot_config(const std::filesystem::path& file) {
  return ConfigReader::load_into<RobotConfig>(file, [](ConfigReader& r, RobotConfig& c) {
    r.read("model", c.model);
    r.read("torque_limit", c.torque_limit, 0.1, 100.0);
    r.read("speed_full_torque", c.speed_full_torque, 0.0, 200.0);
    r.read("speed_zero_torque", c.speed_zero_torque, 0.0, 200.0);
    if (c.speed_zero_torque <= c.speed_full_torque) r.fail("speed_zero_torque", "must exceed speed_full_torque");
    r.read("stand_pose", c.stand_pose, -3.2, 3.2);
    r.read("default_kp", c.default_kp, 0.0, 500.0);
    r.read("default_kd", c.default_kd, 0.0, 50.0);
  });
}

SimConfig load_sim_config(const std::filesystem::path& file) {
  return ConfigReader::load_into<SimConfig>(file, [](ConfigReader& r, SimConfig& c) {
    r.read("physics_hz", c.physics_hz, 500, 10000);
    r.read("policy_hz", c.policy_hz, 10, 10000);
    r.read("estimator_hz", c.estimator_hz, 10, 1000);
    r.read("divergence_speed", c.divergence_speed, 1.0, 1e6);
    if (c.physics_hz % c.policy_hz) r.fail("policy_hz", "must divide physics_hz");
    if (c.policy_hz % c.estimator_hz) r.fail("estimator_hz", "must divide policy_hz");
    if (c.physics_hz / c.estimator_hz > 64) r.fail("estimator_hz", "at most 64 physics steps per estimator tick");
  });
}

namespace {

// The keys of configs/sensors.json, in the file's order, with their ranges.
template <typename Config, typename Visit>
void sensor_fields(Config& c, const Visit& visit) {
  visit("enabled", c.enabled);
  visit("omega", c.omega, 0.0, 10.0);
  visit("gravity", c.gravity, 0.0, 1.0);
  visit("q", c.q, 0.0, 1.0);
  visit("qd", c.qd, 0.0, 50.0);
  visit("accel", c.accel, 0.0, 50.0);
  visit("gyro_bias_walk", c.gyro_bias_walk, 0.0, 1.0);
  visit("accel_bias_walk", c.accel_bias_walk, 0.0, 10.0);
}

}  // namespace

SensorConfig load_sensor_config(const std::filesystem::path& file) {
  return ConfigReader::load_into<SensorConfig>(
      file, [](ConfigReader& r, SensorConfig& c) { sensor_fields(c, ReadFields{r}); });
}

nlohmann::json sensor_config_json(const SensorConfig& c) {
  nlohmann::json j;
  sensor_fields(c, WriteFields<nlohmann::json>{j});
  return j;
}

RandomizationConfig load_randomization_config(const std::filesystem::path& file) {
  return ConfigReader::load_into<RandomizationConfig>(file, [](ConfigReader& r, RandomizationConfig& c) {
    r.read("enabled", c.enabled);
    c.friction = range(r, "friction", 0.05, 3.0);
    c.payload_mass = range(r, "payload_mass", 0.0, 5.0);
    r.read("payload_com_shift", c.payload_com_shift, 0.0, 0.1);
    c.motor_strength = range(r, "motor_strength", 0.1, 2.0);
    c.pd_gain_scale = range(r, "pd_gain_scale", 0.1, 2.0);
    r.read("gyro_bias", c.gyro_bias, 0.0, 1.0);
    r.read("accel_bias", c.accel_bias, 0.0, 5.0);
  });
}

EngineConfig load_engine_config(const std::filesystem::path& root, const std::filesystem::path& robot_file) {
  EngineConfig c;
  c.root = root;
  c.robot = load_robot_config(robot_file.empty() ? root / "configs/robot.json" : robot_file);
  c.sim = load_sim_config(root / "configs/sim.json");
  c.sensors = load_sensor_config(root / "configs/sensors.json");
  c.randomization = load_randomization_config(root / "configs/randomization.json");
  return c;
}

}  // namespace set
