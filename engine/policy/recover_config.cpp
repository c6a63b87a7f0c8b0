#include "engine/policy/recover_config.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "common/config_reader.h"
#include "common/config_writer.h"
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

namespace {

// Every key of recover.json after its comment, in the file's order, with its allowed range.
template <typename Config, typename Visit>
void recover_fields(Config& c, const Visit& visit) {
  visit("fold_pose", c.fold_pose, -3.2, 3.2);
  visit("fold_time", c.fold_time, 0.05, 5);
  visit("still_rate", c.still_rate, 0, 50);
  visit("still_time", c.still_time, 0, 5);
  visit("hold_max", c.hold_max, 0, 5);
  visit("push_reach", c.push_reach, -3.2, 3.2);
  visit("push_snap", c.push_snap, -3.2, 3.2);
  visit("other_reach", c.other_reach, -3.2, 3.2);
  visit("other_snap", c.other_snap, -3.2, 3.2);
  visit("reach_time", c.reach_time, 0.01, 5);
  visit("snap_ramp", c.snap_ramp, 0.01, 5);
  visit("snap_hold", c.snap_hold, 0.01, 5);
  visit("settle_time", c.settle_time, 0.01, 5);
  visit("push_low_side", c.push_low_side);
  visit("stuck_roll", c.stuck_roll, 0, 3.2);
  visit("catch_overshoot", c.catch_overshoot);
  visit("catch_roll", c.catch_roll, 0, 3.2);
  visit("catch_rate", c.catch_rate, 0, 50);
  visit("catch_pose", c.catch_pose, -3.2, 3.2);
  visit("stand_up_cos", c.stand_up_cos, -1, 1);
  visit("kp", c.kp, 0, 500);
  visit("kd", c.kd, 0, 50);
}

}  // namespace

RecoverConfig load_recover_config(const std::filesystem::path& file) {
  return ConfigReader::load_into<RecoverConfig>(
      file, [](ConfigReader& r, RecoverConfig& c) { recover_fields(c, ReadFields{r}); });
}

void save_recover_config(const RecoverConfig& c, const std::filesystem::path& file) {
  nlohmann::ordered_json j;
  j["_comment"] =
      "Reset-policy keyframes; tuned by: set-inspector tune --skill recover (README). Poses: abad (outward +), hip, "
      "knee in rad.";
  recover_fields(c, WriteFields<nlohmann::ordered_json>{j});
  write_config_file(file, j);
}

}  // namespace set
