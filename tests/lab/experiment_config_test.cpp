// The experiment design read from configs/ (configs/collect.json, configs/evaluation/{trials,
// locomotion,skills}.json): the shipped files load with their numbers, and a bad value or an
// unknown key is refused with an error naming the file and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>


#include <nlohmann/json.hpp>

#include "common/config_reader.h"
#include "common/paths.h"
#include "engine/lab/collect/collect_config.h"
#include "engine/lab/evaluation/locomotion_suite_config.h"
#include "engine/lab/evaluation/skill_suite_config.h"
#include "engine/lab/evaluation/trial_rules.h"
#include "tests/common/temp_dir.h"

namespace set {

namespace {

namespace fs = std::filesystem;

fs::path shipped(const std::string& name) { return project_root() / "configs" / name; }

// The shipped file with one change (path: object keys, the last one set), written to a scratch file.
fs::path changed(const std::string& name, const std::vector<std::string>& path, const nlohmann::json& value) {
  std::ifstream in(shipped(name));
  nlohmann::json j = nlohmann::json::parse(in);
  nlohmann::json* at = &j;
  for (const auto& key : path) at = &(*at)[key];
  *at = value;
  static const test::TempDir scratch;  // removed when the tests end
  return scratch.write(fs::path(name).filename().string(), j.dump(2));
}

// Loading throws a ConfigError that names the file and the key.
template <typename Load>
void expect_refused(Load load, const fs::path& file, const std::string& key) {
  try {
    load(file);
    ADD_FAILURE() << file << ": loaded, expected an error naming \"" << key << "\"";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find("\"" + key + "\""), std::string::npos) << what;
  }
  fs::remove(file);
}

}  // namespace

TEST(CollectConfig, ShippedFileLoads) {
  const CollectConfig c = load_collect_config(shipped("collect.json"));
  EXPECT_EQ(c.default_seconds, 20.0);
  EXPECT_TRUE(c.default_stand_up);
  EXPECT_EQ(c.zero_command_probability, 0.1);
  EXPECT_EQ(c.hold_seconds, (std::array<double, 2>{2.0, 5.0}));
  EXPECT_EQ(c.push_probability, 0.15);
  EXPECT_EQ(c.push_speed, (std::array<double, 2>{0.2, 0.6}));
  EXPECT_EQ(c.push_duration, 0.1);
  EXPECT_EQ(c.skill_run_speed, (std::array<double, 2>{0.5, 1.5}));
  EXPECT_EQ(c.skill_vy, 0.2);
  EXPECT_EQ(c.skill_yaw_rate, 0.3);
  EXPECT_EQ(c.flip_request_after, 2.5);
  EXPECT_EQ(c.flip_segment_min, 4.5);
}

TEST(CollectConfig, RefusesABadValueAndAnUnknownKey) {
  expect_refused(load_collect_config, changed("collect.json", {"pushes", "probability"}, 1.5), "pushes.probability");
  expect_refused(load_collect_config, changed("collect.json", {"hold_seconds"}, {5.0, 2.0}), "hold_seconds");
  expect_refused(load_collect_config, changed("collect.json", {"defaults", "start"}, "sitting"), "defaults.start");
  expect_refused(load_collect_config, changed("collect.json", {"hold_secs"}, {2.0, 5.0}), "hold_secs");
}

TEST(TrialRules, ShippedFileLoads) {
  const TrialRules t = load_trial_rules(shipped("evaluation/trials.json"));
  EXPECT_EQ(t.fall.min_height, 0.12);
  EXPECT_EQ(t.fall.min_upright, 0.5);
  EXPECT_EQ(t.fall.lying_height, 0.2);
  EXPECT_EQ(t.fall.lying_seconds, 0.3);
  EXPECT_EQ(t.skill_success.turn_tolerance, M_PI / 6);
  EXPECT_EQ(t.skill_success.heading_tolerance, 20.0 * M_PI / 180.0);
  EXPECT_EQ(t.scenario.window_after_touchdown, 0.5);
  EXPECT_EQ(t.fall.stand_within, 8.0);
  EXPECT_EQ(t.skill_success.verdict_after_landing, 2.0);
  EXPECT_EQ(&trial_rules(project_root()), &trial_rules(project_root()));  // read once
}

TEST(TrialRules, RefusesABadValueAndAnUnknownKey) {
  expect_refused(load_trial_rules, changed("evaluation/trials.json", {"fall", "min_upright"}, 2.0), "fall.min_upright");
  expect_refused(load_trial_rules, changed("evaluation/trials.json", {"scenario_trial", "reset_within"}, "2 s"),
                 "scenario_trial.reset_within");
  expect_refused(load_trial_rules, changed("evaluation/trials.json", {"fall", "tilt"}, 60), "fall.tilt");
}

TEST(LocomotionSuiteConfig, ShippedFileLoads) {
  const LocomotionSuiteConfig c = load_locomotion_suite_config(shipped("evaluation/locomotion.json"));
  EXPECT_EQ(c.tracking.seconds, 11.0);
  EXPECT_EQ(c.tracking.trials_per_seed, 10);
  ASSERT_EQ(c.tracking.vx.size(), 6u);
  EXPECT_EQ(c.tracking.vx.back().vx, 1.5);
  ASSERT_EQ(c.tracking.vy.size(), 4u);
  EXPECT_EQ(c.tracking.vy[1].vy, -0.25);
  EXPECT_EQ(c.tracking.fast.vx, 2.0);
  ASSERT_EQ(c.tracking.yaw_rate.size(), 4u);
  EXPECT_EQ(c.tracking.yaw_rate[0].yaw_rate, -2.0);
  ASSERT_EQ(c.pushes.dv.size(), 4u);
  EXPECT_EQ(c.pushes.dv[2][1], 0.6);
  EXPECT_EQ(c.falls.roll_torque, (std::array<double, 2>{15.0, 25.0}));
  EXPECT_EQ(c.bars.yaw_rate_rmse, 0.15);
  EXPECT_EQ(c.bars.pushes_survived, 0.95);
}

TEST(LocomotionSuiteConfig, RefusesABadValueAndAnUnknownKey) {
  const std::string file = "evaluation/locomotion.json";
  expect_refused(load_locomotion_suite_config, changed(file, {"tracking", "vx"}, {{1.0, 0.0}}), "tracking.vx");
  expect_refused(load_locomotion_suite_config, changed(file, {"bars", "pushes_survived"}, 95), "bars.pushes_survived");
  expect_refused(load_locomotion_suite_config, changed(file, {"falls", "stand_in"}, 8.0), "falls.stand_in");
}

TEST(SkillSuiteConfig, ShippedFileLoads) {
  const SkillSuiteConfig c = load_skill_suite_config(shipped("evaluation/skills.json"));
  EXPECT_EQ(c.run_speed, (std::array<double, 2>{0.5, 1.5}));
  EXPECT_EQ(c.request_at, (std::array<double, 2>{2.5, 4.0}));
  EXPECT_EQ(c.watch, 6.0);
  EXPECT_EQ(c.failed_flip.side_force, (std::array<double, 2>{20.0, 40.0}));
  EXPECT_EQ(c.failed_flip.watch, 14.0);
  EXPECT_EQ(c.apex_error_bar, 0.03);
}

TEST(SkillSuiteConfig, RefusesABadValueAndAnUnknownKey) {
  const std::string file = "evaluation/skills.json";
  expect_refused(load_skill_suite_config, changed(file, {"failed_flip", "duration"}, -1), "failed_flip.duration");
  expect_refused(load_skill_suite_config, changed(file, {"request_at"}, {4.0, 2.5}), "request_at");
  expect_refused(load_skill_suite_config, changed(file, {"bars", "apex"}, 0.03), "bars.apex");
}

}  // namespace set
