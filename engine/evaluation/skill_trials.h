#pragma once
// Policy II acceptance trials: a skill requested while running (issue "Policy II").
#include "engine/evaluation/trials.h"

namespace set {

struct SkillTrialResult {
  bool accepted = false;   // the policy took the request
  bool landed = false;     // the skill reached its landing phase
  bool success = false;    // landed on its feet, back in Locomotion, no fall within 2 s, heading kept
  double apex = 0;         // m, highest true trunk-CoM height between request and landing
  double target = 0;       // m, the requested apex
  double heading_change = 0;  // rad, |yaw after − yaw before|
  double rotation = 0;     // rad, net pitch (backflip) or roll (sideflip) turned in the air
  int reset_triggers = 0;  // during the skill and the 2 s after
  double speed = 0;        // m/s, the running command
};

// The true trunk yaw (rad), for metrics; and an angle wrapped into [−π, π].
double trunk_yaw(const Sim& sim);
double wrap_angle(double a);
// The success rule once a skill has landed and 2 s have passed: back in Locomotion, a flip has
// turned 360° ± 30° (rotation, rad), the heading has changed by at most 20° (rad).
bool skill_succeeded(Skill skill, bool in_locomotion, double rotation, double heading_change);

// Running at a speed drawn from [0.5, 1.5] m/s, the skill is requested at a random time.
SkillTrialResult run_skill_trial(const TrialSetup& setup, Skill skill, uint64_t seed);

}  // namespace set
