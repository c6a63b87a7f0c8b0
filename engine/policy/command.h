#pragma once
// The user's command to the policy (cmd in o: vx, vy, yaw rate, target jump height, jump signal).
#include <algorithm>
#include <cmath>
#include <string>

namespace set {

struct Command {
  double vx = 0, vy = 0, yaw_rate = 0;  // m/s, m/s, rad/s, body frame
  double jump_height = 0.4;             // m, cmd[3] of o: the latest accepted skill request's apex target
};

struct CommandRange {
  double vx_lo = -1.0, vx_hi = 2.0, vy = 0.6, yaw_rate = 2.0;
  // The envelope inside the box: turning at speed asks for a centripetal acceleration |vx·ω|,
  // and fast running leaves less lateral authority (vy tapers by half from |vx| = 1 to 2 m/s).
  double centripetal = 1.5;  // m/s², well inside the 0.4 friction floor of the randomization (3.9 m/s²)
};

// Clamps into the range; returns a description of what was clamped ("" if nothing).
inline std::string clamp_command(Command& c, const CommandRange& r = {}) {
  std::string what;
  auto clip = [&what](double& v, double lo, double hi, const char* name) {
    double clipped = std::clamp(v, lo, hi);
    if (clipped != v) what += std::string(what.empty() ? "" : ", ") + name + " clamped to [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    v = clipped;
  };
  clip(c.vx, r.vx_lo, r.vx_hi, "vx");
  double vy_max = r.vy * (1.0 - 0.5 * std::clamp(std::abs(c.vx) - 1.0, 0.0, 1.0));
  clip(c.vy, -vy_max, vy_max, "vy");
  double yaw_max = std::min(r.yaw_rate, r.centripetal / std::max(std::abs(c.vx), 1e-3));
  clip(c.yaw_rate, -yaw_max, yaw_max, "yaw_rate");
  return what;
}

}  // namespace set
