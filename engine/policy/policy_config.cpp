#include "engine/policy/policy_config.h"

#include "common/config_reader.h"

namespace set {

LocomotionConfig load_locomotion_config(const std::filesystem::path& file) {
  auto r = ConfigReader::from_file(file);
  LocomotionConfig c;
  c.gait_period = r.number("gait_period", 0.1, 1.0);
  c.duty_walk = r.number("duty_walk", 0.2, 0.8);
  c.duty_run = r.number("duty_run", 0.2, 0.8);
  c.run_speed = r.number("run_speed", 0.0, 5.0);
  c.swing_height = r.number("swing_height", 0.0, 0.15);
  c.touchdown_depth = r.number("touchdown_depth", 0.0, 0.05);
  c.raibert_gain = r.number("raibert_gain", 0.0, 1.0);
  c.foothold_clamp = r.number("foothold_clamp", 0.0, 0.5);
  c.command_accel = r.numbers<3>("command_accel", 0.01, 100);
  c.velocity_gain = r.number("velocity_gain", 0.0, 50);
  c.velocity_integral_gain = r.number("velocity_integral_gain", 0.0, 200);
  c.yaw_integral_gain = r.number("yaw_integral_gain", 0.0, 500);
  c.yaw_accel_limit = r.number("yaw_accel_limit", 0.0, 500);
  c.accel_limit = r.number("accel_limit", 0.0, 50);
  c.height_kp = r.number("height_kp", 0.0, 1000);
  c.height_kd = r.number("height_kd", 0.0, 100);
  c.attitude_kp = r.numbers<2>("attitude_kp", 0.0, 2000);
  c.attitude_kd = r.numbers<3>("attitude_kd", 0.0, 200);
  c.body_inertia = r.numbers<3>("body_inertia", 0.001, 1.0);
  c.friction = r.number("friction", 0.05, 2.0);
  c.max_normal_force = r.number("max_normal_force", 1.0, 1000);
  c.force_regularization = r.number("force_regularization", 0.0, 1.0);
  c.torque_weight = r.number("torque_weight", 0.0, 1000);
  c.swing_kp = r.numbers<3>("swing_kp", 0.0, 500);
  c.swing_kd = r.numbers<3>("swing_kd", 0.0, 50);
  c.stance_kd = r.numbers<3>("stance_kd", 0.0, 50);
  r.finish();
  return c;
}

StandConfig load_stand_config(const std::filesystem::path& file) {
  auto r = ConfigReader::from_file(file);
  StandConfig c;
  c.h_walk = r.number("h_walk", 0.1, 0.5);
  c.stand_up_time = r.number("stand_up_time", 0.05, 10);
  c.stand_settle_time = r.number("stand_settle_time", 0.0, 10);
  c.joint_kp = r.numbers<3>("joint_kp", 0.0, 500);
  c.joint_kd = r.numbers<3>("joint_kd", 0.0, 50);
  c.reset_cos_threshold = r.number("reset_cos_threshold", -1.0, 1.0);
  c.reset_hold_time = r.number("reset_hold_time", 0.0, 5.0);
  r.finish();
  return c;
}

PolicyConfig load_policy_config(const std::filesystem::path& root) {
  PolicyConfig c;
  c.locomotion = load_locomotion_config(root / "configs/policy/locomotion.json");
  c.stand = load_stand_config(root / "configs/policy/stand.json");
  c.recover = load_recover_config(root / "configs/skills/recover.json");
  c.jump = load_jump_config(root / "configs/skills/jump.json");
  if (std::filesystem::exists(root / "configs/skills/backflip.json"))
    c.backflip = load_flip_config(root / "configs/skills/backflip.json");
  if (std::filesystem::exists(root / "configs/skills/sideflip.json"))
    c.sideflip = load_flip_config(root / "configs/skills/sideflip.json");
  return c;
}

}  // namespace set
