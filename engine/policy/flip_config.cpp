#include "engine/policy/flip_config.h"

#include "common/config_reader.h"

namespace set {

FlipConfig load_flip_config(const std::filesystem::path& file) {
  auto r = ConfigReader::from_file(file);
  FlipConfig c;
  c.axis = r.integer("axis", 0, 1);
  c.direction = r.number("direction", -1, 1) < 0 ? -1.0 : 1.0;
  c.height_range = r.numbers<2>("height_range", 0.2, 1.0);
  c.approach_speed = r.number("approach_speed", 0.0, 2.0);
  c.step_time = r.number("step_time", 0.0, 0.5);
  c.rotate_accel = r.number("rotate_accel", -9.81, 50);
  c.crouch_height = r.number("crouch_height", 0.1, 0.3);
  c.crouch_time = r.number("crouch_time", 0.0, 1.0);
  c.crouch_tilt = r.number("crouch_tilt", 0.0, 0.6);
  c.launch_spin = r.number("launch_spin", 0.0, 1.0);
  c.push_velocity_gain = r.number("push_velocity_gain", 0.0, 500);
  c.push_accel_max = r.number("push_accel_max", 0.0, 100);
  c.spin_rate = r.number("spin_rate", 0.0, 30);
  c.spin_gain = r.number("spin_gain", 0.0, 500);
  c.spin_accel_max = r.number("spin_accel_max", 0.0, 1000);
  c.lead_release = r.number("lead_release", 0.0, 3.2);
  c.push_timeout = r.number("push_timeout", 0.01, 2.0);
  c.leg_extension_limit = r.number("leg_extension_limit", 0.1, 0.32);
  c.tuck_foot_height = r.number("tuck_foot_height", 0.08, 0.31);
  c.landing_foot_height = r.number("landing_foot_height", 0.1, 0.31);
  c.open_time = r.number("open_time", 0.0, 1.0);
  c.flight_kp = r.numbers<3>("flight_kp", 0.0, 500);
  c.flight_kd = r.numbers<3>("flight_kd", 0.0, 50);
  c.touchdown_compression = r.number("touchdown_compression", 0.0, 0.1);
  c.max_flight_time = r.number("max_flight_time", 0.1, 3.0);
  c.landing_time = r.number("landing_time", 0.0, 3.0);
  r.finish();
  return c;
}

}  // namespace set
