#pragma once
// The running jump (the paper's RJ): from a trot touchdown, crouch on all four feet, push until
// the *estimated* vertical speed reaches what the target apex needs from the *estimated* height,
// hold a landing pose in flight (feet placed for the running speed), detect touchdown from o
// (leg compression, or the estimated height), land on all four, hand back to Locomotion.
#include "engine/policy/balance_controller.h"
#include "engine/policy/skill_state.h"

namespace set {

class RunningJump : public SkillState {
 public:
  RunningJump(const PolicyConfig& policy, const JumpConfig& config);
  void enter(const RobotView& view) override;
  JointTargets run(const PolicyTick& tick) override;
  std::optional<StateId> next(const PolicyTick& tick) const override;
  std::array<double, kNumLegs> stance_phase() const override;

  std::array<double, 2> height_range() const override { return config_.height_range; }
  bool masks_reset_trigger() const override { return phase_ == Phase::Crouch || phase_ == Phase::Push; }
  const char* phase_name() const override;
  std::optional<SkillApproach> approach() const override { return SkillApproach{config_.max_speed, false}; }
  bool landed() const { return phase_ == Phase::Land || phase_ == Phase::Done; }

 private:
  enum class Phase { Crouch, Push, Flight, Land, Done };
  void begin(Phase phase, double now);
  JointTargets stance(const RobotView& view, const BodyTarget& target, const std::array<bool, kNumLegs>& legs) const;
  Eigen::Vector3d landing_foot(int leg) const;

  PolicyConfig policy_;
  JumpConfig config_;
  BalanceController balance_;
  Phase phase_ = Phase::Crouch;
  double phase_start_ = 0, now_ = 0;
  double predicted_flight_ = 0;  // s, from take-off to touchdown, from the estimates
};

}  // namespace set
