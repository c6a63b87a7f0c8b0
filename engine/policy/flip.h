#pragma once
// A running flip (the paper's RB and RS), played back from an offline-tuned plan as MIT's Mini
// Cheetah flips are (docs/policy.md): from a trot touchdown (the trot slowed
// to the approach speed) the trailing pair steps under its hips; all four legs gather into the
// crouch pose by PD, for the plan's time or until the gyro-integrated turn reaches its push_turn
// (the sideflip's crouch already tips the trunk over); the push plays the plan's feed-forward
// torque knots on hip and knee (no PD: the lead legs throw the trunk up about the pivot legs, then
// the pivot legs push off); in flight the legs tuck, and unfold for the landing when the
// gyro-integrated turn reaches the plan's opening angle (or earlier, when the *estimated* height
// and vertical velocity say the ground is near); touchdown is read from the estimate; land by PD,
// back to Locomotion.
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

  std::array<double, 2> height_range() const override { return config_.height_range; }
  bool masks_reset_trigger() const override { return phase_ < Phase::Flight; }
  std::optional<SkillApproach> approach() const override { return SkillApproach{config_.approach_speed, true}; }
  const char* phase_name() const override;
  double turned() const { return turned_; }  // rad about the flip axis, from the gyro

 private:
  enum class Phase { Step, Crouch, Push, Flight, Land, Done };
  void begin(Phase phase, double now);
  bool is_lead(int leg) const;
  const FlipGroup& group(int leg) const { return is_lead(leg) ? config_.lead : config_.pivot; }
  JointTargets pose(LegTriple FlipGroup::*which, double kp, double kd) const;
  JointTargets push(double progress) const;
  JointTargets step(const RobotView& view, double progress) const;
  bool ground_is_near(const RobotView& view) const;

  PolicyConfig policy_;
  FlipConfig config_;
  BalanceController balance_;
  Phase phase_ = Phase::Crouch;
  double phase_start_ = 0;
  bool opened_ = false;
  double turned_ = 0;
};

}  // namespace set
