#pragma once
// The reset policy's keyframes (configs/skills/recover.json, tuned by `set-inspector tune
// --skill recover`). Leg poses are (abad, hip, knee) in rad with abad signed outward (+ away from
// the body's centre line), so one pose serves the left and the right legs.
#include <array>
#include <filesystem>
#include <vector>

namespace set {

struct RecoverConfig {
  std::array<double, 3> fold_pose{0.0, 1.38, -2.5};
  double fold_time = 0.8;  // s
  // Before each decision the legs hold the fold until the body turns slower than still_rate
  // for still_time, or for hold_max at most.
  double still_rate = 0.5, still_time = 0.1, hold_max = 1.0;  // rad/s, s, s
  // Roll-over: the pushing side reaches over the back to the ground, then snaps its knees.
  std::array<double, 3> push_reach{0.65, 2.75, -2.4}, push_snap{0.65, 2.75, -0.6};
  std::array<double, 3> other_reach{-0.68, 1.38, -2.5}, other_snap{-0.68, 1.38, -2.5};
  double reach_time = 0.6, snap_ramp = 0.1, snap_hold = 0.5, settle_time = 0.6;  // s
  bool push_low_side = true;  // push with the legs of the side nearer the ground
  double stuck_roll = 0.2;     // rad: a roll that turned the body less than this from the same side → the other side next
  // After the snap, once the body rolls within catch_roll of upright faster than catch_rate
  // (rad, rad/s) towards the side that did not push, that side spreads to catch_pose.
  bool catch_overshoot = true;
  double catch_roll = 0.8, catch_rate = 0.0;
  std::array<double, 3> catch_pose{0.68, 1.0, -2.0};
  double stand_up_cos = 0.5;  // after folding, upright beyond this: stand up instead of rolling
  std::array<double, 3> kp{60, 80, 60}, kd{2.5, 2.0, 1.5};

  // The tuner's view: a flat parameter vector and its bounds.
  std::vector<double> to_vector() const;
  void from_vector(const std::vector<double>& v);
  static std::vector<std::array<double, 2>> bounds();
};

RecoverConfig load_recover_config(const std::filesystem::path& file);
void save_recover_config(const RecoverConfig& config, const std::filesystem::path& file);

}  // namespace set
