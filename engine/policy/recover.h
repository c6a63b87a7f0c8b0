#pragma once
#include "engine/policy/fsm_state.h"
#include "engine/policy/recover_config.h"

namespace set {

// The reset policy: fold the legs; if lying on the side or back, the legs of one side reach
// over the back and snap straight to roll the robot over, then fold again; once upright, hand
// over to StandUp (research/controllers.md §1.5). Keyframes in configs/skills/recover.json.
class Recover : public FsmState {
 public:
  explicit Recover(const RecoverConfig& config) : config_(config) {}
  StateId id() const override { return StateId::Recover; }
  void enter(const RobotView& view) override;
  JointTargets run(const PolicyTick& tick) override;
  std::optional<StateId> next(const PolicyTick& tick) const override;

 private:
  enum class Phase { Fold, Reach, Snap, Settle, Done };
  void begin(Phase phase, const RobotView& view, double now);
  RecoverConfig config_;
  Phase phase_ = Phase::Fold;
  double phase_start_ = 0;
  bool push_left_ = true;
  int attempts_ = 0;  // roll-overs tried since enter()
  std::array<double, kNumJoints> from_{};
};

}  // namespace set
