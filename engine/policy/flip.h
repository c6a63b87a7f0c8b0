#pragma once
// A running flip (the paper's RB and RS): from a trot touchdown (the trot slowed to the approach
// speed), step the trailing pair under its hips and crouch on all four feet; push
// with all four, the lead legs (front for a backflip, the rising side for a sideflip) turning the
// trunk about the pivot legs; let the lead legs go and push on with the pivot legs to the take-off
// speed the apex needs from the *estimated* height; tuck in flight, unfold along gravity when the
// gyro-integrated turn nears a full circle; detect touchdown from o; land on all four, back to
// Locomotion.
#include "engine/policy/balance_controller.h"
#include "engine/policy/flip_config.h"
#include "engine/policy/skill_state.h"

namespace set {

class Flip : public SkillState {
 public:
  Flip(const PolicyConfig& policy, const FlipConfig& config);
  void enter(const RobotView& view) override;
  JointTargets run(const PolicyTick& tick) override;
  std::optional<StateId> next(const PolicyTick& tick) const override;
  std::array<double, kNumLegs> stance_phase() const override;

  void set_target_height(double h) override { target_height_ = h; }
  std::array<double, 2> height_range() const override { return config_.height_range; }
  bool jump_signal() const override { return jump_signal_; }
  bool masks_reset_trigger() const override { return phase_ < Phase::Flight; }
  std::optional<double> approach_speed() const override { return config_.approach_speed; }
  void set_push_legs(const std::array<bool, kNumLegs>& legs) override { planted_ = legs; }
  const char* phase_name() const override;
  double heading_change() const override { return heading_change_; }
  double turned() const { return turned_; }  // rad about the flip axis, from the gyro

 private:
  enum class Phase { Step, Crouch, Rotate, Launch, Flight, Land, Done };
  void begin(Phase phase, double now);
  bool is_lead(int leg) const;
  double extension(const RobotView& view, int leg) const;
  JointTargets stance(const RobotView& view, const BodyTarget& target, const std::array<bool, kNumLegs>& legs,
                      double foot_height) const;
  JointTargets step(const RobotView& view, double progress) const;
  // rate: the turn rate about the flip axis (signed with the flip's direction), rad/s.
  JointTargets push(const RobotView& view, const BodyTarget& target, double rate, double spin_share);
  Eigen::Vector3d flight_foot(const RobotView& view, int leg, double height, bool along_gravity) const;

  PolicyConfig policy_;
  FlipConfig config_;
  BalanceController balance_;
  Phase phase_ = Phase::Crouch;
  double phase_start_ = 0, now_ = 0, target_height_ = 0.45;
  bool jump_signal_ = false, opened_ = false;
  double heading_change_ = 0, turned_ = 0, opened_at_ = 0;
  std::array<bool, kNumLegs> pushing_{true, true, true, true};
  std::array<bool, kNumLegs> planted_{true, true, true, true};  // the trot pair that touched down
  Eigen::Vector3d run_velocity_ = Eigen::Vector3d::Zero();
};

}  // namespace set
