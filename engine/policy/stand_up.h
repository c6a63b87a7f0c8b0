#pragma once
#include "engine/policy/fsm_state.h"

namespace set {

// Joint-space interpolation from the pose at entry to the stand pose, then Stand.
class StandUp : public FsmState {
 public:
  explicit StandUp(const PolicyConfig& config) : config_(config) {}
  StateId id() const override { return StateId::StandUp; }
  void enter(const RobotView& view) override;
  JointTargets run(const PolicyTick& tick) override;
  std::optional<StateId> next(const PolicyTick& tick) const override;

 private:
  PolicyConfig config_;
  std::array<double, kNumJoints> start_{};
};

}  // namespace set
