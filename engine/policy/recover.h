#pragma once
#include "engine/policy/fsm_state.h"

namespace set {

// The reset policy: fold the legs, roll onto the belly if lying on the side or back, then hand
// over to StandUp (research/controllers.md §1.5, CyberDog2 timings and gains).
class Recover : public FsmState {
 public:
  explicit Recover(const PolicyConfig& config) : config_(config) {}
  StateId id() const override { return StateId::Recover; }
  void enter(const RobotView& view) override;
  JointTargets run(const PolicyTick& tick) override;
  std::optional<StateId> next(const PolicyTick& tick) const override;

 private:
  enum class Phase { Fold, RollOver, Settle, Done };
  void begin(Phase phase, const RobotView& view, double now);
  PolicyConfig config_;
  Phase phase_ = Phase::Fold;
  double phase_start_ = 0;
  int roll_direction_ = 1;  // +1: the left legs push, rolling the robot to its right
  std::array<double, kNumJoints> from_{};
};

}  // namespace set
