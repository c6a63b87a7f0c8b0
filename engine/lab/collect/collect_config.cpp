#include "engine/lab/collect/collect_config.h"

#include "common/config_reader.h"
#include "engine/scenario/request.h"

namespace set {

CollectConfig load_collect_config(const std::filesystem::path& file) {
  return ConfigReader::load_into<CollectConfig>(file, [](ConfigReader& r, CollectConfig& c) {
    r.read_section("defaults", c, [](ConfigReader& d, CollectConfig& c) {
      d.read("seconds", c.default_seconds, 0.1, 3600);
      c.default_stand_up = d.string("start", {"stand_up", "locomotion"}) == "stand_up";
    });
    r.read("zero_command_probability", c.zero_command_probability, 0, 1);
    c.hold_seconds = r.interval("hold_seconds", 0.01, 600);
    r.read("tracking_after", c.tracking_after, 0, 600);
    r.read_section("pushes", c, [](ConfigReader& p, CollectConfig& c) {
      p.read("probability", c.push_probability, 0, 1);
      c.push_speed = p.interval("speed", 0, 20);
      p.read("duration", c.push_duration, 0.001, 10);
      c.push_at = p.interval("at", 0, 1);
    });
    r.read_section("knockdowns", c, [](ConfigReader& k, CollectConfig& c) {
      k.read("probability", c.knockdown_probability, 0, 1);
      c.knockdown_force = k.interval("force", 0, Limits::kPushForceMax);
      k.read("lift", c.knockdown_lift, 0, 10);
      k.read("duration", c.knockdown_duration, Limits::kPushDurationMin, Limits::kPushDurationMax);
      c.knockdown_at = k.interval("at", 0, 1);
    });
    r.read_section("skill_segments", c, [](ConfigReader& s, CollectConfig& c) {
      c.skill_run_speed = s.interval("run_speed", -5, 5);
      s.read("vy", c.skill_vy, 0, 5);
      s.read("yaw_rate", c.skill_yaw_rate, 0, 10);
      s.read("request_after", c.skill_request_after, 0, 600);
      s.read("request_margin", c.skill_request_margin, 0, 600);
      s.read("min_seconds", c.skill_segment_min, 0, 600);
    });
    r.read_section("flip_segments", c, [](ConfigReader& f, CollectConfig& c) {
      f.read("request_after", c.flip_request_after, 0, 600);
      f.read("min_seconds", c.flip_segment_min, 0, 600);
    });
  });
}

CollectConfig collect_config(const std::filesystem::path& root) {
  return load_collect_config(root / "configs" / "collect.json");
}

}  // namespace set
