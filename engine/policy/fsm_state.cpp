#include "engine/policy/fsm_state.h"

namespace set {

const char* state_name(StateId id) {
  switch (id) {
    case StateId::Passive: return "passive";
    case StateId::StandUp: return "stand_up";
    case StateId::Stand: return "stand";
    case StateId::Locomotion: return "locomotion";
    case StateId::Recover: return "recover";
    case StateId::Skill: return "skill";
  }
  return "?";
}

JointTargets joint_pose_targets(const std::array<double, kNumJoints>& pose, const std::array<double, 3>& kp,
                                const std::array<double, 3>& kd) {
  JointTargets t;
  t.q = pose;
  for (int k = 0; k < kNumJoints; ++k) {
    t.kp[k] = kp[k % 3];
    t.kd[k] = kd[k % 3];
  }
  return t;
}

std::array<double, kNumJoints> uniform_pose(const std::array<double, 3>& leg_pose) {
  std::array<double, kNumJoints> q{};
  for (int k = 0; k < kNumJoints; ++k) q[k] = leg_pose[k % 3];
  return q;
}

}  // namespace set
