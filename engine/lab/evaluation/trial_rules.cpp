#include "engine/lab/evaluation/trial_rules.h"

#include "common/config_once.h"
#include "common/config_reader.h"

namespace set {

TrialRules load_trial_rules(const std::filesystem::path& file) {
  return ConfigReader::load(file, [](ConfigReader& r) {
    TrialRules t;
    t.fall = r.section("fall", [](ConfigReader& f) {
      FallRule rule;
      rule.min_height = f.number("min_height", 0, 1);
      rule.min_upright = f.number("min_upright", -1, 1);
      rule.lying_height = f.number("lying_height", 0, 1);
      rule.lying_seconds = f.number("lying_seconds", 0, 10);
      return rule;
    });
    t.skill_success = r.section("skill_success", [](ConfigReader& s) {
      SkillSuccessRule rule;
      rule.turn_tolerance = s.number("turn_tolerance", 0, 3.15);
      rule.heading_tolerance = s.number("heading_tolerance", 0, 3.15);
      return rule;
    });
    t.scenario = r.section("scenario_trial", [](ConfigReader& w) {
      ScenarioTrialWindows windows;
      windows.window_after_touchdown = w.number("window_after_touchdown", 0, 60);
      windows.window_if_no_touchdown = w.number("window_if_no_touchdown", 0, 60);
      windows.success_hold = w.number("success_hold", 0, 60);
      windows.trigger_before_fall = w.number("trigger_before_fall", 0, 60);
      windows.reset_within = w.number("reset_within", 0, 60);
      windows.stand_within = w.number("stand_within", 0, 600);
      return windows;
    });
    return t;
  });
}

const TrialRules& trial_rules(const std::filesystem::path& root) {
  return config_once(root / "configs" / "evaluation" / "trials.json", &load_trial_rules);
}

}  // namespace set
