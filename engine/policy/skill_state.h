#pragma once
// A skill in the FSM's skill slot (the running jump, backflip, sideflip): entered from
// Locomotion at a trot touchdown, handing back to Locomotion once landed.
#include <array>
#include <optional>

#include "engine/policy/fsm_state.h"

namespace set {

class SkillState : public FsmState {
 public:
  StateId id() const override { return StateId::Skill; }
  // The requested trunk-CoM apex (m), checked against height_range() before.
  virtual void set_target_height(double h) = 0;
  virtual std::array<double, 2> height_range() const = 0;
  // The trot pair that has just touched down (some skills push with it alone).
  virtual void set_push_legs(const std::array<bool, kNumLegs>& legs) { (void)legs; }
  // cmd[4] of o while the skill runs (DESIGN.md: cleared at ĥ ≥ target, touchdown or 1 s).
  virtual bool jump_signal() const = 0;
  // While pushing off the ground the trunk tilts on purpose: the reset trigger is held off.
  virtual bool masks_reset_trigger() const = 0;
  virtual const char* phase_name() const = 0;
  // Locomotion slows to this speed (m/s) before the skill starts; nullopt: starts at any speed.
  virtual std::optional<double> approach_speed() const { return std::nullopt; }
  // Yaw turned since the request, from the gyro: Locomotion turns it back after landing.
  virtual double heading_change() const = 0;
};

}  // namespace set
