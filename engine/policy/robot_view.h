#pragma once
// What the policy knows of the robot at one tick: o parsed into legs, plus the estimate ô'.
// Built from o and the estimator's output only: never from the simulator.
#include <array>
#include <cmath>

#include <Eigen/Dense>

#include "engine/policy/command.h"
#include "estimator/types.h"

namespace set {

struct RobotView {
  Eigen::Vector3d omega, gravity;  // body frame; gravity is the unit vector pointing down
  std::array<Eigen::Vector3d, kNumLegs> q, qd, foot;  // per leg; foot = sphere centre, body frame
  double height = 0;               // ĥ: trunk-CoM height estimate
  Eigen::Vector3d velocity;        // v̂: trunk-CoM velocity estimate, body frame
  double roll = 0, pitch = 0;      // from the projected gravity
  double upright = 1;              // cos(g_p, (0,0,−1)) = −gravity_z (normalized)
  double vertical_velocity = 0;    // world vertical velocity, −φ·v̂

  static RobotView from(const Observation& o, const Privileged& estimate) {
    RobotView v;
    v.omega = {o.omega(0), o.omega(1), o.omega(2)};
    v.gravity = {o.gravity(0), o.gravity(1), o.gravity(2)};
    double n = v.gravity.norm();
    if (n > 1e-6) v.gravity /= n;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      v.q[leg] = {o.q(3 * leg), o.q(3 * leg + 1), o.q(3 * leg + 2)};
      v.qd[leg] = {o.qd(3 * leg), o.qd(3 * leg + 1), o.qd(3 * leg + 2)};
      v.foot[leg] = {o.foot(leg, 0), o.foot(leg, 1), o.foot(leg, 2)};
    }
    v.height = estimate.h;
    v.velocity = {estimate.vx, estimate.vy, estimate.vz};
    v.roll = std::atan2(-v.gravity[1], -v.gravity[2]);
    v.pitch = std::atan2(v.gravity[0], std::hypot(v.gravity[1], v.gravity[2]));
    v.upright = -v.gravity[2];
    v.vertical_velocity = -v.gravity.dot(v.velocity);
    return v;
  }
};

}  // namespace set
