#pragma once
// A push: a force and/or torque on the trunk for a duration, in the body or world frame.
#include <array>
#include <cmath>

namespace set {

struct Push {
  std::array<double, 3> force{};   // N
  std::array<double, 3> torque{};  // N·m
  double start = 0;                // s, sim time
  double duration = 0.1;           // s
  bool body_frame = false;         // false: world axes; true: trunk axes, rotated every step
};

// |force| in N (a push's impulse is this times the time it acts).
inline double force_magnitude(const Push& p) { return std::hypot(p.force[0], p.force[1], p.force[2]); }

// The push that gives the whole robot a velocity change dv (m/s, world axes) over duration.
inline Push push_for_velocity_change(const std::array<double, 3>& dv, double total_mass, double start,
                                     double duration) {
  Push p;
  for (int i = 0; i < 3; ++i) p.force[i] = total_mass * dv[i] / duration;
  p.start = start;
  p.duration = duration;
  return p;
}

}  // namespace set
