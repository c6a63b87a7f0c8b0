#pragma once
// configs/collect.json: the experiment design of a dataset — how long each command segment is
// held, how often it stands still, the pushes of walk episodes and the skill segments of skill
// episodes (collector.h says how they are drawn).
#include <array>
#include <filesystem>

namespace set {

struct CollectConfig {
  double default_seconds = 0;     // s per episode when --seconds is not given
  bool default_stand_up = false;  // --start stand_up (true) or locomotion when not given
  double zero_command_probability = 0;  // per command segment: stand still
  std::array<double, 2> hold_seconds{};  // s: each segment is held a time drawn from here
  double tracking_after = 0;  // s after each command change: tracking is counted from then
  // Walk episodes: a push in the middle of a segment (at a fraction of its hold drawn from
  // push_at) of a horizontal whole-robot velocity change drawn from push_speed, over push_duration.
  double push_probability = 0;           // per command segment
  std::array<double, 2> push_speed{};    // m/s
  double push_duration = 0;              // s
  std::array<double, 2> push_at{};       // fraction of the segment's hold
  // Walk episodes: a knockdown in the middle of a segment (at a fraction of its hold drawn from
  // knockdown_at), a sideways shove to the left or right with a lift, of a force drawn from
  // knockdown_force over knockdown_duration, in the heading frame: (0, ±1, knockdown_lift). It
  // tips a trotting robot over, so that the data hold tilted and (with --keep-falls) falling
  // trunks, the rows the reset policy's trigger reads.
  double knockdown_probability = 0;         // per command segment (--knockdowns)
  std::array<double, 2> knockdown_force{};  // N
  double knockdown_lift = 0;                // z of the direction before it is normalized
  double knockdown_duration = 0;            // s
  std::array<double, 2> knockdown_at{};     // fraction of the segment's hold
  // Skill episodes (jump, ...): each segment runs forward at a speed from skill_run_speed, with a
  // lateral and a yaw command drawn from ±skill_vy, ±skill_yaw_rate, and requests the skill once,
  // at a target height drawn from the skill's height range, between skill_request_after s into
  // the segment and skill_request_margin s before its end. No pushes.
  std::array<double, 2> skill_run_speed{};  // m/s
  double skill_vy = 0;              // m/s
  double skill_yaw_rate = 0;        // rad/s
  double skill_request_after = 0;   // s
  double skill_request_margin = 0;  // s
  double skill_segment_min = 0;     // s: skill segments last at least this long
  // Flip segments run straight (no lateral or yaw command: a backflip with them fell in 5 of 12
  // trials, none without) and leave the robot time to settle after the previous flip's landing
  // (a second flip 0.7 s after a landing failed in 12 of 12).
  double flip_request_after = 0;  // s
  double flip_segment_min = 0;    // s
};

CollectConfig load_collect_config(const std::filesystem::path& file);  // throws ConfigError naming file and key
// root/configs/collect.json
CollectConfig collect_config(const std::filesystem::path& root);

}  // namespace set
