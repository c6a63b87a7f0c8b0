#include "estimator/observation_names.h"

#include <algorithm>

namespace set {

const std::array<std::string, kObsDim>& observation_names() {
  static const std::array<std::string, kObsDim> names = [] {
    std::array<std::string, kObsDim> n;
    int i = 0;
    for (const char* axis : {"x", "y", "z"}) n[i++] = std::string("omega_") + axis;
    for (const char* axis : {"x", "y", "z"}) n[i++] = std::string("gravity_") + axis;
    for (const char* quantity : {"q", "qd"})
      for (const char* leg : {"FR", "FL", "RR", "RL"})
        for (const char* joint : {"abad", "hip", "knee"}) n[i++] = std::string(quantity) + "_" + leg + "_" + joint;
    for (const char* leg : {"FR", "FL", "RR", "RL"})
      for (const char* axis : {"x", "y", "z"}) n[i++] = std::string("foot_") + leg + "_" + axis;
    for (const char* cmd : {"vx", "vy", "yaw_rate", "jump_height", "jump"}) n[i++] = std::string("cmd_") + cmd;
    return n;
  }();
  return names;
}

const std::array<std::string, kPrivDim>& privileged_names() {
  static const std::array<std::string, kPrivDim> names = {"h", "vx", "vy", "vz"};
  return names;
}

int observation_index(const std::string& name) {
  const auto& names = observation_names();
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

}  // namespace set
