#pragma once
#include "engine/policy/balance_controller.h"
#include "engine/policy/fsm_state.h"

namespace set {

// All four feet in stance under the balance controller at h_walk; Locomotion after settling.
class Stand : public FsmState {
 public:
  explicit Stand(const PolicyConfig& config) : config_(config), balance_(config.locomotion, config.mass) {}
  StateId id() const override { return StateId::Stand; }
  JointTargets run(const PolicyTick& tick) override;
  std::optional<StateId> next(const PolicyTick& tick) const override;

 private:
  PolicyConfig config_;
  BalanceController balance_;
};

}  // namespace set
