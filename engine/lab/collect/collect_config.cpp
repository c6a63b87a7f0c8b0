#include "engine/lab/collect/collect_config.h"

#include "common/config_reader.h"

namespace set {

CollectConfig load_collect_config(const std::filesystem::path& file) {
  return ConfigReader::load(file, [](ConfigReader& r) {
    CollectConfig c;
    r.section("defaults", [&c](ConfigReader& d) {
      c.default_seconds = d.number("seconds", 0.1, 3600);
      c.default_stand_up = d.string("start", {"stand_up", "locomotion"}) == "stand_up";
      return 0;
    });
    c.zero_command_probability = r.number("zero_command_probability", 0, 1);
    c.hold_seconds = r.interval("hold_seconds", 0.01, 600);
    c.tracking_after = r.number("tracking_after", 0, 600);
    r.section("pushes", [&c](ConfigReader& p) {
      c.push_probability = p.number("probability", 0, 1);
      c.push_speed = p.interval("speed", 0, 20);
      c.push_duration = p.number("duration", 0.001, 10);
      c.push_at = p.interval("at", 0, 1);
      return 0;
    });
    r.section("skill_segments", [&c](ConfigReader& s) {
      c.skill_run_speed = s.interval("run_speed", -5, 5);
      c.skill_vy = s.number("vy", 0, 5);
      c.skill_yaw_rate = s.number("yaw_rate", 0, 10);
      c.skill_request_after = s.number("request_after", 0, 600);
      c.skill_request_margin = s.number("request_margin", 0, 600);
      c.skill_segment_min = s.number("min_seconds", 0, 600);
      return 0;
    });
    r.section("flip_segments", [&c](ConfigReader& f) {
      c.flip_request_after = f.number("request_after", 0, 600);
      c.flip_segment_min = f.number("min_seconds", 0, 600);
      return 0;
    });
    return c;
  });
}

CollectConfig collect_config(const std::filesystem::path& root) {
  return load_collect_config(root / "configs" / "collect.json");
}

}  // namespace set
