#include "engine/policy/recover_config.h"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/config_reader.h"
#include "engine/policy/joint_ranges.h"

namespace set {

std::vector<double> RecoverConfig::to_vector() const {
  std::vector<double> v;
  for (const auto* pose : {&push_reach, &push_snap, &other_reach, &other_snap})
    v.insert(v.end(), pose->begin(), pose->end());
  v.insert(v.end(), {reach_time, snap_ramp, snap_hold, push_low_side ? 1.0 : -1.0});
  return v;
}

void RecoverConfig::from_vector(const std::vector<double>& v) {
  auto b = bounds();
  auto at = [&](size_t i) { return std::clamp(v[i], b[i][0], b[i][1]); };
  size_t i = 0;
  for (auto* pose : {&push_reach, &push_snap, &other_reach, &other_snap})
    for (auto& x : *pose) x = at(i++);
  reach_time = at(i++);
  snap_ramp = at(i++);
  snap_hold = at(i++);
  push_low_side = at(i++) > 0;
}

std::vector<std::array<double, 2>> RecoverConfig::bounds() {
  std::vector<std::array<double, 2>> b;
  for (int pose = 0; pose < 4; ++pose) b.insert(b.end(), kJointLimits.begin(), kJointLimits.end());
  b.insert(b.end(), {{0.2, 1.5}, {0.03, 0.5}, {0.2, 1.5}, {-1.0, 1.0}});
  return b;
}

RecoverConfig load_recover_config(const std::filesystem::path& file) {
  return ConfigReader::load_into<RecoverConfig>(file, [](ConfigReader& r, RecoverConfig& c) {
    r.read("fold_pose", c.fold_pose, -3.2, 3.2);
    r.read("fold_time", c.fold_time, 0.05, 5);
    r.read("still_rate", c.still_rate, 0, 50);
    r.read("still_time", c.still_time, 0, 5);
    r.read("hold_max", c.hold_max, 0, 5);
    r.read("push_reach", c.push_reach, -3.2, 3.2);
    r.read("push_snap", c.push_snap, -3.2, 3.2);
    r.read("other_reach", c.other_reach, -3.2, 3.2);
    r.read("other_snap", c.other_snap, -3.2, 3.2);
    r.read("reach_time", c.reach_time, 0.01, 5);
    r.read("snap_ramp", c.snap_ramp, 0.01, 5);
    r.read("snap_hold", c.snap_hold, 0.01, 5);
    r.read("settle_time", c.settle_time, 0.01, 5);
    r.read("push_low_side", c.push_low_side);
    r.read("stuck_roll", c.stuck_roll, 0, 3.2);
    r.read("catch_overshoot", c.catch_overshoot);
    r.read("catch_roll", c.catch_roll, 0, 3.2);
    r.read("catch_rate", c.catch_rate, 0, 50);
    r.read("catch_pose", c.catch_pose, -3.2, 3.2);
    r.read("stand_up_cos", c.stand_up_cos, -1, 1);
    r.read("kp", c.kp, 0, 500);
    r.read("kd", c.kd, 0, 50);
  });
}

void save_recover_config(const RecoverConfig& c, const std::filesystem::path& file) {
  nlohmann::ordered_json j;
  j["_comment"] =
      "Reset-policy keyframes; tuned by: set-inspector tune --skill recover (README). Poses: abad (outward +), hip, "
      "knee in rad.";
  j["fold_pose"] = c.fold_pose;
  j["fold_time"] = c.fold_time;
  j["still_rate"] = c.still_rate;
  j["still_time"] = c.still_time;
  j["hold_max"] = c.hold_max;
  j["push_reach"] = c.push_reach;
  j["push_snap"] = c.push_snap;
  j["other_reach"] = c.other_reach;
  j["other_snap"] = c.other_snap;
  j["reach_time"] = c.reach_time;
  j["snap_ramp"] = c.snap_ramp;
  j["snap_hold"] = c.snap_hold;
  j["settle_time"] = c.settle_time;
  j["push_low_side"] = c.push_low_side;
  j["stuck_roll"] = c.stuck_roll;
  j["catch_overshoot"] = c.catch_overshoot;
  j["catch_roll"] = c.catch_roll;
  j["catch_rate"] = c.catch_rate;
  j["catch_pose"] = c.catch_pose;
  j["stand_up_cos"] = c.stand_up_cos;
  j["kp"] = c.kp;
  j["kd"] = c.kd;
  std::ofstream out(file);
  if (!out) throw ConfigError(file.string() + ": cannot write");
  out << j.dump(2) << "\n";
}

}  // namespace set
