#pragma once
// Locomotion by a learned walking policy (learned_walk.h): at its own rate (50 Hz) it reads o,
// the command and, for a ground_true policy, the driving estimate ô' in place of the truth it was
// trained with; between its ticks the FSM holds its joint targets. No skills start from here.
#include <vector>

#include "engine/policy/fsm_state.h"
#include "engine/policy/learned_walk.h"

namespace set {

class LearnedLocomotion : public FsmState {
 public:
  LearnedLocomotion(const PolicyConfig& config, const LearnedWalk& walk);
  StateId id() const override { return StateId::Locomotion; }
  void enter(const RobotView& view) override;
  JointTargets run(const PolicyTick& tick) override;
  // The command it walks by (the latest tick's).
  const Command& command() const { return command_; }

 private:
  ActorPolicy actor_;
  WalkPolicyInput input_;
  std::array<double, kNumJoints> stand_;
  double period_;  // s, 1 / the policy's rate
  int ticks_until_act_ = 0;
  JointTargets held_;
  Command command_;
  std::vector<float> obs_, action_;
};

}  // namespace set
