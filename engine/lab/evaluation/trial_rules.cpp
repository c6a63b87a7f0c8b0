#include "engine/lab/evaluation/trial_rules.h"

#include "common/config_once.h"
#include "common/config_reader.h"

namespace set {

TrialRules load_trial_rules(const std::filesystem::path& file) {
  return ConfigReader::load(file, [](ConfigReader& r) {
    TrialRules t;
    t.fall = r.section("fall", [](ConfigReader& f) {
      FallRule rule;
      f.read("min_height", rule.min_height, 0, 1);
      f.read("min_upright", rule.min_upright, -1, 1);
      f.read("lying_height", rule.lying_height, 0, 1);
      f.read("lying_seconds", rule.lying_seconds, 0, 10);
      return rule;
    });
    t.skill_success = r.section("skill_success", [](ConfigReader& s) {
      SkillSuccessRule rule;
      s.read("turn_tolerance", rule.turn_tolerance, 0, 3.15);
      s.read("heading_tolerance", rule.heading_tolerance, 0, 3.15);
      return rule;
    });
    t.scenario = r.section("scenario_trial", [](ConfigReader& w) {
      ScenarioTrialWindows windows;
      w.read("window_after_touchdown", windows.window_after_touchdown, 0, 60);
      w.read("window_if_no_touchdown", windows.window_if_no_touchdown, 0, 60);
      w.read("success_hold", windows.success_hold, 0, 60);
      w.read("trigger_before_fall", windows.trigger_before_fall, 0, 60);
      w.read("reset_within", windows.reset_within, 0, 60);
      w.read("stand_within", windows.stand_within, 0, 600);
      return windows;
    });
    return t;
  });
}

const TrialRules& trial_rules(const std::filesystem::path& root) {
  return config_once(root / "configs" / "evaluation" / "trials.json", &load_trial_rules);
}

}  // namespace set
