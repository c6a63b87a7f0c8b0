#pragma once
// Policy II acceptance trials: a skill requested while running (docs/policy.md, "Measuring it").
#include <optional>
#include <string>

#include "engine/lab/evaluation/trials.h"

namespace set {

struct SkillTrialResult {
  bool accepted = false;   // the policy took the request
  bool landed = false;     // the skill reached its landing phase
  bool success = false;    // landed, no body on the floor, back in Locomotion, no fall within 2 s, heading kept
  double apex = 0;         // m, highest true trunk-CoM height between request and landing
  double target = 0;       // m, the requested apex
  double heading_change = 0;  // rad, |yaw after − yaw before|
  double rotation = 0;     // rad, net pitch (backflip) or roll (sideflip) turned in the air
  int reset_triggers = 0;  // during the skill and the 2 s after
  double speed = 0;        // m/s, the running command
  double upright_after = -1;  // cos(tilt) when the trial ended (shapes the flip tuner's search)
  bool trunk_contact = false;  // a body but the feet touched the floor between take-off and landing (TakeoffContactMeter)
};

// The true trunk yaw (rad), for metrics; and an angle wrapped into [−π, π].
double trunk_yaw(const Sim& sim);
double wrap_angle(double a);
// The net signed turn of the trunk about a flip's axis (pitch for a backflip, roll for a
// sideflip), summed from its attitude tick by tick: wobbles while crouching or landing cancel.
class FlipTurnMeter {
 public:
  explicit FlipTurnMeter(Skill skill) : skill_(skill) {}
  // Reads the attitude; adds the change since the last call when counting.
  void update(const Sim& sim, bool counting);
  double rotation() const { return turn_ < 0 ? -turn_ : turn_; }  // rad

 private:
  Skill skill_;
  double turn_ = 0, last_pitch_ = 0, last_roll_ = 0;
};

// Whether a body but the feet (Sim::non_foot_touches_floor) touched the floor between a skill's
// take-off, the first tick of its "flight" phase, and its landing, the skill handing back (its
// land phase included): what a person sees as a skill that came down on its body. Contacts
// before the take-off (a flip's crouch and push) do not count. Update it every tick from the request on.
class TakeoffContactMeter {
 public:
  void update(const Sim& sim, bool in_skill, const char* phase);
  bool touched() const { return touched_; }
  // s from the take-off to the touchdown (the flight phase's end); 0 until both have happened.
  double flight_time() const { return touchdown_at_ >= 0 ? touchdown_at_ - takeoff_at_ : 0.0; }

 private:
  bool airborne_ = false, landed_ = false, touched_ = false;
  double takeoff_at_ = -1, touchdown_at_ = -1;  // s of sim time
};

// The success rule once a skill has landed and its hold has passed: back in Locomotion, no body
// but the feet on the floor between take-off and landing (body_contact), a flip has turned 360°
// within the rule's turn tolerance (rotation, rad), the heading has changed by at most its heading
// tolerance (rad).
bool skill_succeeded(const SkillSuccessRule& rule, Skill skill, bool in_locomotion, double rotation,
                     double heading_change, bool body_contact = false);
// The same rule's verdict in words: "success", or the first part it breaks, in this order:
// "not in locomotion", "body on the floor", "rotation" (a flip's turn off 360° by more than the
// tolerance), "heading".
const char* skill_verdict(const SkillSuccessRule& rule, Skill skill, bool in_locomotion, double rotation,
                          double heading_change, bool body_contact = false);

// Running at a speed drawn from the suite's run_speed (configs/evaluation/skills.json), or at
// `speed` (m/s) where given, the skill is requested at a random time.
SkillTrialResult run_skill_trial(const TrialSetup& setup, Skill skill, uint64_t seed,
                                 std::optional<double> speed = std::nullopt);

struct FailedFlipResult {
  bool pushed = false;     // the flip reached its flight and the push was applied
  bool fell = false;       // it then lay on the ground (FallRule)
  bool triggered = false;  // the reset policy started
  bool stood = false;      // back in Locomotion, upright, at walking height within the suite's stand_within
  int triggers_in_air = 0;  // reset triggers while the true trunk CoM was above h*_walk
  std::string report;       // the policy's skill report at the first reset trigger
};
// A flip made to fail: as run_skill_trial, then early in the flight a torque against the turn
// (and a sideways shove) stops the rotation, so the robot comes down on its back or side.
FailedFlipResult run_failed_flip_trial(const TrialSetup& setup, Skill skill, uint64_t seed);

}  // namespace set
