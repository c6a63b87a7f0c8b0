#pragma once
// Shared helpers for engine tests: configs with noise and randomization switched off.
#include "common/paths.h"
#include "engine/robot/config.h"
#include "engine/robot/sim.h"

namespace set::test {

inline EngineConfig nominal_config() {
  EngineConfig c = load_engine_config(project_root());
  c.sensors.enabled = false;
  c.randomization.enabled = false;
  return c;
}

inline JointTargets stand_targets(const RobotConfig& robot) {
  JointTargets t;
  t.q = stand_joint_pose(robot);
  for (int k = 0; k < kNumJoints; ++k) {
    t.kp[k] = robot.default_kp[k % 3];
    t.kd[k] = robot.default_kd[k % 3];
  }
  return t;
}

}  // namespace set::test
