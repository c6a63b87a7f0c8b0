#include "engine/policy/policy_config.h"

#include "common/config_reader.h"
#include "engine/policy/skill_table.h"

namespace set {

LocomotionConfig load_locomotion_config(const std::filesystem::path& file) {
  return ConfigReader::load_into<LocomotionConfig>(file, [](ConfigReader& r, LocomotionConfig& c) {
    r.read("gait_period", c.gait_period, 0.1, 1.0);
    r.read("duty_walk", c.duty_walk, 0.2, 0.8);
    r.read("duty_run", c.duty_run, 0.2, 0.8);
    r.read("run_speed", c.run_speed, 0.0, 5.0);
    r.read("swing_height", c.swing_height, 0.0, 0.15);
    r.read("touchdown_depth", c.touchdown_depth, 0.0, 0.05);
    r.read("raibert_gain", c.raibert_gain, 0.0, 1.0);
    r.read("foothold_clamp", c.foothold_clamp, 0.0, 0.5);
    r.read("command_accel", c.command_accel, 0.01, 100);
    r.read("velocity_gain", c.velocity_gain, 0.0, 50);
    r.read("velocity_integral_gain", c.velocity_integral_gain, 0.0, 200);
    r.read("yaw_integral_gain", c.yaw_integral_gain, 0.0, 500);
    r.read("yaw_accel_limit", c.yaw_accel_limit, 0.0, 500);
    r.read("accel_limit", c.accel_limit, 0.0, 50);
    r.read("height_kp", c.height_kp, 0.0, 1000);
    r.read("height_kd", c.height_kd, 0.0, 100);
    r.read("attitude_kp", c.attitude_kp, 0.0, 2000);
    r.read("attitude_kd", c.attitude_kd, 0.0, 200);
    r.read("body_inertia", c.body_inertia, 0.001, 1.0);
    r.read("friction", c.friction, 0.05, 2.0);
    r.read("max_normal_force", c.max_normal_force, 1.0, 1000);
    r.read("force_regularization", c.force_regularization, 0.0, 1.0);
    r.read("torque_weight", c.torque_weight, 0.0, 1000);
    r.read("swing_kp", c.swing_kp, 0.0, 500);
    r.read("swing_kd", c.swing_kd, 0.0, 50);
    r.read("stance_kd", c.stance_kd, 0.0, 50);
  });
}

StandConfig load_stand_config(const std::filesystem::path& file) {
  return ConfigReader::load_into<StandConfig>(file, [](ConfigReader& r, StandConfig& c) {
    r.read("h_walk", c.h_walk, 0.1, 0.5);
    r.read("stand_up_time", c.stand_up_time, 0.05, 10);
    r.read("stand_settle_time", c.stand_settle_time, 0.0, 10);
    r.read("joint_kp", c.joint_kp, 0.0, 500);
    r.read("joint_kd", c.joint_kd, 0.0, 50);
    r.read("reset_cos_threshold", c.reset_cos_threshold, -1.0, 1.0);
    r.read("reset_hold_time", c.reset_hold_time, 0.0, 5.0);
  });
}

PolicyConfig load_policy_config(const std::filesystem::path& root) {
  PolicyConfig c;
  c.locomotion = load_locomotion_config(root / "configs/policy/locomotion.json");
  c.stand = load_stand_config(root / "configs/policy/stand.json");
  c.recover = load_recover_config(root / "configs/skills/recover.json");
  for (Skill skill : all_skills()) {
    const SkillEntry& entry = skill_entry(skill);
    const std::filesystem::path file = root / entry.config_file();
    if (entry.required || std::filesystem::exists(file)) entry.load(file, c);
  }
  return c;
}

}  // namespace set
