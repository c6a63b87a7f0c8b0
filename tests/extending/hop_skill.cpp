#include "tests/extending/hop_skill.h"

#include "common/config_reader.h"

namespace set::example {

HopConfig load_hop_config(const std::filesystem::path& file) {
  return ConfigReader::load_into<HopConfig>(file, [](ConfigReader& r, HopConfig& c) {
    r.read("height_range", c.height_range, 0.2, 0.6);
    r.read("crouch_time", c.crouch_time, 0.05, 1.0);
    r.read("push_time", c.push_time, 0.02, 0.5);
    r.read("crouch_pose", c.crouch_pose, -3.0, 3.0);
    r.read("push_pose", c.push_pose, -3.0, 3.0);
  });
}

namespace {

// Crouch, push (the legs straightened with stiff PD), land (the stand pose, soft), back to the trot.
class Hop : public SkillState {
  static constexpr double kLandTime = 0.6;  // s: in the stand pose with soft gains before the trot
  static constexpr double kPushKp = 90;     // N·m/rad: the torque clamp (12 N·m) limits what it gives

 public:
  Hop(const PolicyConfig& policy, const HopConfig& config)
      : SkillState(config.height_range[0]), stand_(policy.stand_pose), gains_(policy.stand), config_(config) {}
  void enter(const RobotView& view) override { start(view); }

  JointTargets run(const PolicyTick& tick) override {
    track_heading(tick);
    clear_jump_signal_when_due(tick.estimate.h, tick.time_in_state);
    const double t = tick.time_in_state;
    const bool crouching = t < config_.crouch_time, pushing = !crouching && t < config_.crouch_time + config_.push_time;
    const auto& pose = crouching ? config_.crouch_pose : pushing ? config_.push_pose : stand_;
    JointTargets targets;
    for (int leg = 0; leg < kNumLegs; ++leg)
      for (int j = 0; j < 3; ++j) {
        targets.q[3 * leg + j] = pose[j];
        targets.kp[3 * leg + j] = pushing ? kPushKp : gains_.joint_kp[j] * (crouching ? 1.0 : 0.6);
        targets.kd[3 * leg + j] = gains_.joint_kd[j];
      }
    return targets;
  }
  std::optional<StateId> next(const PolicyTick& tick) const override {
    if (tick.time_in_state >= config_.crouch_time + config_.push_time + kLandTime) return StateId::Locomotion;
    return std::nullopt;
  }
  std::array<double, 2> height_range() const override { return config_.height_range; }
  bool masks_reset_trigger() const override { return false; }
  const char* phase_name() const override { return "hop"; }

 private:
  std::array<double, 3> stand_;
  StandConfig gains_;
  HopConfig config_;
};

}  // namespace

// The one registration: name, the dashboard's label and key, the config reader.
Skill hop_skill() {
  static const Skill skill = register_skill(skill_entry_of<Hop, HopConfig>("hop", "Hop", "h", load_hop_config));
  return skill;
}
const Skill registered_at_start = hop_skill();

}  // namespace set::example
