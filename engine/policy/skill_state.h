#pragma once
// A skill in the FSM's skill slot (the running jump, backflip, sideflip): entered from
// Locomotion at a trot touchdown, handing back to Locomotion once landed.
#include <array>
#include <optional>

#include "engine/policy/fsm_state.h"
#include "engine/policy/heading_meter.h"

namespace set {

// How Locomotion approaches a pending skill: the trot slows to at most max_speed (m/s) first and,
// when straight, stops side-stepping and turning.
struct SkillApproach {
  double max_speed = 0;
  bool straight = false;
};

class SkillState : public FsmState {
 public:
  StateId id() const override { return StateId::Skill; }
  // The requested trunk-CoM apex (m), checked against height_range() before.
  void set_target_height(double h) { target_height_ = h; }
  virtual std::array<double, 2> height_range() const = 0;
  // The trot pair that has just touched down (some skills push with it alone).
  void set_push_legs(const std::array<bool, kNumLegs>& legs) { push_legs_ = legs; }
  // cmd[4] of o while the skill runs (cleared at ĥ ≥ target, touchdown or 1 s: docs/policy.md).
  bool jump_signal() const { return jump_signal_; }
  // While pushing off the ground the trunk tilts on purpose: the reset trigger is held off.
  virtual bool masks_reset_trigger() const = 0;
  virtual const char* phase_name() const = 0;
  // How the trot approaches the skill; nullopt: the skill starts at any speed.
  virtual std::optional<SkillApproach> approach() const { return std::nullopt; }
  // Heading turned since the skill started, from the gyro: Locomotion turns it back after landing.
  double heading_change() const { return heading_.change(); }

 protected:
  explicit SkillState(double target_height) : target_height_(target_height) {}
  // The jump signal clears when ĥ reaches the target or 1 s after the request
  // (and at touchdown, which each skill detects itself).
  void clear_jump_signal_when_due(double estimated_height, double time_in_state) {
    if (estimated_height >= target_height_ || time_in_state >= 1.0) jump_signal_ = false;
  }
  // On entering: the run's velocity is kept, the jump signal raised, the heading meter started.
  void start(const RobotView& view) {
    run_velocity_ = {view.velocity.x(), view.velocity.y(), 0};
    jump_signal_ = true;
    heading_.reset(view.gravity);
  }
  // Every tick of the skill: the gyro's turn.
  void track_heading(const PolicyTick& tick) { heading_.update(tick.view.omega, tick.dt); }

  double target_height_;  // m
  bool jump_signal_ = false;
  HeadingMeter heading_;
  std::array<bool, kNumLegs> push_legs_{true, true, true, true};
  Eigen::Vector3d run_velocity_ = Eigen::Vector3d::Zero();  // m/s, at entry, kept through the skill
};

}  // namespace set
