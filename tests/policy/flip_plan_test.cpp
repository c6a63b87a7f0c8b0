// A flip plan with a dense push (FlipGroup::target, gain; engine/lab/tuning/flip_plan_space.h):
// its file round trip and errors, the dense form of a plan pushing with the torques it had, and
// its playback from a run keeping every joint within the robot's torque limit.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "common/paths.h"
#include "engine/lab/evaluation/trials.h"
#include "engine/lab/tuning/flip_plan_space.h"
#include "engine/lab/tuning/flip_trajopt.h"
#include "engine/policy/flip_config.h"
#include "engine/policy/skill_table.h"

namespace set {

namespace {

FlipConfig shipped(const std::string& name) {
  return load_flip_config(project_root() / ("configs/skills/" + name + ".json"));
}

std::filesystem::path temp_file(const std::string& name) { return std::filesystem::temp_directory_path() / name; }

}  // namespace

TEST(FlipPlan, DensePlanKeepsThePushTorquesAndRoundTripsThroughItsFile) {
  const FlipConfig side = shipped("sideflip");
  const FlipConfig dense = dense_flip_plan(side, 11);
  ASSERT_TRUE(has_push_targets(dense));
  ASSERT_EQ(dense.lead.torque.size(), 11u);
  ASSERT_EQ(dense.pivot.target.size(), 11u);
  ASSERT_EQ(dense.pivot.gain.size(), 11u);
  // The shipped plan's 6 knots at progress 0, 0.2, ... 1 are knots 0, 2, ... 10 of the dense one.
  for (size_t k = 0; k < side.lead.torque.size(); ++k)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(dense.lead.torque[2 * k][j], side.lead.torque[k][j], 1e-12);
  EXPECT_EQ(dense.lead.target[4], side.lead.crouch);
  EXPECT_EQ(dense.lead.gain[4], 0.0);
  const auto file = temp_file("set_flip_dense_round_trip.json");
  FlipConfig changed = dense;
  std::vector<double> x = dense_plan_vector(dense);
  const auto bounds = dense_plan_bounds(dense, 12.0);
  ASSERT_EQ(bounds.size(), x.size());
  for (size_t i = 0; i < x.size(); ++i) x[i] = bounds[i][0] + 0.37 * (bounds[i][1] - bounds[i][0]);
  set_dense_plan_vector(changed, x);
  save_flip_config(changed, file);
  const FlipConfig back = load_flip_config(file);
  EXPECT_EQ(dense_plan_vector(back), x);
  EXPECT_EQ(back.push_kp, changed.push_kp);
  EXPECT_EQ(back.lead.target, changed.lead.target);
  EXPECT_EQ(back.pivot.gain, changed.pivot.gain);
  std::filesystem::remove(file);
  EXPECT_THROW(set_dense_plan_vector(changed, std::vector<double>(x.size() + 1, 0.0)), std::invalid_argument);
  EXPECT_THROW(dense_plan_vector(side), std::invalid_argument);  // no targets
  // The backflip holds its abad joints: fewer numbers per knot.
  const FlipConfig back_dense = dense_flip_plan(shipped("backflip"), 11);
  EXPECT_LT(dense_plan_vector(back_dense).size(), x.size());
}

TEST(FlipPlan, FileErrorsNameTheFileAndTheKey) {
  const auto file = temp_file("set_flip_dense_bad.json");
  save_flip_config(dense_flip_plan(shipped("sideflip"), 8), file);
  nlohmann::json good;
  std::ifstream(file) >> good;
  auto expect_error = [&](const nlohmann::json& json, const std::string& key) {
    std::ofstream(file) << json.dump();
    try {
      load_flip_config(file);
      ADD_FAILURE() << "accepted a plan with a bad " << key;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("set_flip_dense_bad.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  nlohmann::json short_target = good;
  short_target["lead"]["target"].erase(0);
  expect_error(short_target, "target");
  nlohmann::json long_gain = good;
  long_gain["pivot"]["gain"].push_back(0.5);
  expect_error(long_gain, "gain");
  nlohmann::json big_gain = good;
  big_gain["pivot"]["gain"][0] = 1.5;
  expect_error(big_gain, "gain");
  nlohmann::json alone = good;
  alone["lead"].erase("gain");
  expect_error(alone, "gain");
  nlohmann::json one_sided = good;
  one_sided["pivot"].erase("gain");
  one_sided["pivot"].erase("target");
  expect_error(one_sided, "pivot");
  nlohmann::json no_gains = good;
  no_gains.erase("push_kp");
  expect_error(no_gains, "push_kp");
  nlohmann::json unknown = good;
  unknown["lead"]["targets"] = good["lead"]["target"];
  expect_error(unknown, "targets");
  // Torques above the robot's limit: the file reader takes them (it knows no robot), the check names the knot.
  nlohmann::json strong = good;
  strong["pivot"]["torque"][4] = 12.5;
  std::ofstream(file) << strong.dump();
  const FlipConfig loaded = load_flip_config(file);
  try {
    check_flip_torques(loaded, 12.0, file.string());
    ADD_FAILURE() << "a 12.5 N·m knot passed the 12 N·m check";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("pivot.torque: knot 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("set_flip_dense_bad.json"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(check_flip_torques(loaded, 13.0, file.string()));
  std::filesystem::remove(file);
}

// A dense plan at the bounds' extremes (every torque knot at ±12 N·m, the stiffest PD) played from
// a run: no joint ever gets more than the robot's 12 N·m.
TEST(FlipPlan, PlaybackStaysWithinTheTorqueLimit) {
  TrialSetup setup = load_trial_setup(project_root());
  const double limit = setup.engine.robot.torque_limit;
  FlipTrajoptOptions options;
  FlipConfig plan = trajopt_start_plan(shipped("sideflip"), options);
  std::vector<double> x = dense_plan_vector(plan);
  const auto bounds = dense_plan_bounds(plan, limit);
  for (size_t i = 0; i < x.size(); ++i) x[i] = (i % 2 ? bounds[i][1] : bounds[i][0]);
  set_dense_plan_vector(plan, x);
  check_flip_torques(plan, limit, "the extreme plan");
  setup.policy.*skill_entry(Skill::Sideflip).flip = plan;
  Episode episode(setup.engine, setup.policy);
  episode.add_builtin_estimator("truth");
  episode.reset(5);
  Command c;
  c.vx = 1.2;
  episode.set_command(c);
  const Sim& sim = episode.sim();
  while (sim.time() < 2.4) episode.tick();
  ASSERT_EQ(episode.request_skill(Skill::Sideflip), "");
  bool pushed = false;
  double largest = 0;
  while (sim.time() < 4.0) {
    episode.tick();
    pushed |= std::string(episode.policy().skill_phase()) == "push";
    for (double tau : sim.last_torques()) largest = std::max(largest, std::abs(tau));
  }
  EXPECT_TRUE(pushed);
  EXPECT_LE(largest, limit);
  EXPECT_GT(largest, 0.9 * limit);  // the plan does ask for the limit
}

}  // namespace set
