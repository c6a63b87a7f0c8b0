#include "engine/lab/evaluation/trial_rules.h"

#include "common/config_once.h"
#include "common/config_reader.h"

namespace set {

TrialRules load_trial_rules(const std::filesystem::path& file) {
  return ConfigReader::load_into<TrialRules>(file, [](ConfigReader& r, TrialRules& t) {
    r.read_section("fall", t.fall, [](ConfigReader& f, FallRule& rule) {
      f.read("min_height", rule.min_height, 0, 1);
      f.read("min_upright", rule.min_upright, -1, 1);
      f.read("lying_height", rule.lying_height, 0, 1);
      f.read("lying_seconds", rule.lying_seconds, 0, 10);
      f.read("stand_within", rule.stand_within, 0, 600);
    });
    r.read_section("skill_success", t.skill_success, [](ConfigReader& s, SkillSuccessRule& rule) {
      s.read("turn_tolerance", rule.turn_tolerance, 0, 3.15);
      s.read("heading_tolerance", rule.heading_tolerance, 0, 3.15);
      s.read("verdict_after_landing", rule.verdict_after_landing, 0, 60);
    });
    r.read_section("scenario_trial", t.scenario, [](ConfigReader& w, ScenarioTrialWindows& windows) {
      w.read("window_after_touchdown", windows.window_after_touchdown, 0, 60);
      w.read("window_if_no_touchdown", windows.window_if_no_touchdown, 0, 60);
      w.read("trigger_before_fall", windows.trigger_before_fall, 0, 60);
      w.read("reset_within", windows.reset_within, 0, 60);
      w.read("airborne_at_end", windows.airborne_at_end, 0.05, 60);
    });
  });
}

const TrialRules& trial_rules(const std::filesystem::path& root) {
  return config_once(root / "configs" / "evaluation" / "trials.json", &load_trial_rules);
}

}  // namespace set
