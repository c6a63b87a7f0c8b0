#include "engine/lab/evaluation/skill_suite_config.h"

#include "common/config_once.h"
#include "common/config_reader.h"

namespace set {

SkillSuiteConfig load_skill_suite_config(const std::filesystem::path& file) {
  return ConfigReader::load_into<SkillSuiteConfig>(file, [](ConfigReader& r, SkillSuiteConfig& c) {
    c.run_speed = r.interval("run_speed", -5, 5);
    c.request_at = r.interval("request_at", 0, 600);
    r.read("watch", c.watch, 0, 600);
    r.read_section("failed_flip", c.failed_flip, [](ConfigReader& f, SkillSuiteConfig::FailedFlip& x) {
      x.push_delay = f.interval("push_delay", 0, 10);
      f.read("duration", x.duration, 0.001, 10);
      x.counter_torque = f.interval("counter_torque", 0, 500);
      x.side_force = f.interval("side_force", 0, 5000);
      f.read("watch", x.watch, 0, 600);
    });
    r.read_section("bars", c, [](ConfigReader& b, SkillSuiteConfig& x) {
      b.read("apex_error", x.apex_error_bar, 0, 1);
      b.read("success", x.success_bar, 0, 1);
    });
    r.read("sweep_speeds", c.sweep_speeds, -5, 5);
  });
}

const SkillSuiteConfig& skill_suite_config(const std::filesystem::path& root) {
  return config_once(root / "configs" / "evaluation" / "skills.json", &load_skill_suite_config);
}

}  // namespace set
