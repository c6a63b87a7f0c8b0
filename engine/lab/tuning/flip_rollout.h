#pragma once
// One rollout of the flip trajectory optimizer (tune --method trajopt): a running flip requested
// from a run at 1.0–1.5 m/s after a gently turning run-up, truth driving (no other estimator
// runs), sensor noise and randomization as the setup has them. The robot moves only by the
// policy's joint targets through the actuator model; truth is read for the score alone. A body but
// the feet on the floor from take-off (the flight phase) until back in Locomotion, as the
// evaluation counts it, or the trunk on the floor at any time of the skill, fails the rollout; a
// leg's body (knee, thigh, abad) on the floor before take-off costs less. The rollout stops where
// its verdict is known: at the trunk on the floor, at a fall, or verdict_after_landing after
// touchdown.
#include <cstdint>
#include <string>

#include "engine/lab/evaluation/skill_trials.h"

namespace set {

struct FlipRolloutRange {
  double speed[2] = {1.0, 1.5};       // m/s: the running command
  double yaw_rate = 0.3;              // rad/s: the run-up turns at a rate drawn within ±this
  double request_at[2] = {2.3, 3.0};  // s
};

struct FlipRollout {
  bool accepted = false, landed = false, success = false;
  bool body_contact = false;         // a body but the feet on the floor from take-off until back in Locomotion
  bool trunk_contact = false;        // the trunk body (trunk, head) on the floor at any time of the skill
  bool ground_contact = false;       // a body but the feet on the floor before take-off (step, crouch, push)
  int contact_ticks = 0;             // policy ticks of body_contact
  int ground_ticks = 0;              // policy ticks of ground_contact
  std::string contact_phase;         // the skill's phase at the first contact of either kind
  std::string contact_geom;          // the robot geom on the floor there (trunk, head1, FL_knee_bump, ...)
  double speed_at_request = 0;       // m/s, true forward speed of the trunk
  double min_speed_before_push = 0;  // m/s, slowest true forward speed from the request to the push
  double apex = 0;                   // m, highest true trunk-CoM height between the skill's start and landing
  double rotation = 0;               // rad, net turn about the flip's axis
  double peak_rotation = 0;          // rad, the most of it reached during the skill
  double heading_change = 0;         // rad
  double upright_after = -1;         // cos(tilt) at the end
  double takeoff_vz = 0;             // m/s, fastest true upward speed of the trunk in the push (and 50 ms after)
  double takeoff_rate = 0;           // rad/s, fastest true body rate about the flip's axis then, signed with the turn
  double flight_time = 0;            // s in the flight phase
  std::string verdict;               // "success" or the failure's class (flip_failure_classes)
};

// The classes a rollout's verdict takes, in the order reports list them.
const std::vector<std::string>& flip_failure_classes();

FlipRollout run_flip_rollout(const TrialSetup& setup, Skill skill, const FlipRolloutRange& range, uint64_t seed);

// The optimizer's reward for one rollout, in [0, 3.7]: 1 for a success with neither body nor trunk
// contact, plus shaping terms — 0.4 without body contact (less 0.4 per 50 ticks of it), 0.15
// without the trunk's, 0.15 without ground contact (less 0.15 per 50 ticks), 1 − |turn − 360°| /
// 360°, 0.2 × uprightness at the end, 0.4 × the apex's way from 0.25 m to apex_target, 0.2 landed
// back in Locomotion, 0.2 × the slowest speed before the push over 0.8 m/s.
double flip_rollout_reward(const FlipRollout& r, double apex_target);

}  // namespace set
