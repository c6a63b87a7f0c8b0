#pragma once
#include "engine/policy/fsm_state.h"

namespace set {

// Motors damp only: what the robot does before it is told to stand.
class Passive : public FsmState {
 public:
  StateId id() const override { return StateId::Passive; }
  JointTargets run(const PolicyTick&) override {
    JointTargets t;
    t.kd.fill(0.5);
    return t;
  }
};

}  // namespace set
