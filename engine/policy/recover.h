#pragma once
#include "engine/policy/fsm_state.h"
#include "engine/policy/recover_config.h"

namespace set {

// The reset policy: fold the legs and wait until the body lies still; if it lies on the side or
// back, the legs of the lower side reach over the back and snap straight to roll the robot over,
// then fold and wait again; once upright, hand over to StandUp (docs/policy.md).
// A roll that overshoots upright is caught by the legs of the side the body rolls towards.
// Keyframes in configs/skills/recover.json.
class Recover : public FsmState {
 public:
  explicit Recover(const RecoverConfig& config) : config_(config) {}
  StateId id() const override { return StateId::Recover; }
  void enter(const RobotView& view) override;
  JointTargets run(const PolicyTick& tick) override;
  std::optional<StateId> next(const PolicyTick& tick) const override;

  enum class Phase { Fold, Hold, Reach, Snap, Settle, Done };
  Phase phase() const { return phase_; }
  int attempts() const { return attempts_; }  // roll-overs tried since enter()

 private:
  void begin(Phase phase, const RobotView& view, double now);
  void decide(const RobotView& view, double now);  // after Hold: stand up or roll, and from which side
  RecoverConfig config_;
  Phase phase_ = Phase::Fold;
  double phase_start_ = 0;
  double still_for_ = 0;        // s the body has turned slower than still_rate, in Hold
  bool push_left_ = true;
  int attempts_ = 0;
  double attempt_roll_ = 0;     // rad, roll when the last roll-over started
  bool catching_ = false;       // the legs of the side away from the push spread to stop an overshoot
  std::array<double, kNumJoints> from_{};
};

}  // namespace set
