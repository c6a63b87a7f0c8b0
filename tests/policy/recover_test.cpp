// The reset policy (engine/policy/recover.*): its decisions on hand-made views, and in closed loop
// from lying on the back (a failed flip) and from the pushed falls that once rocked it side to back.
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <fstream>

#include "common/config_reader.h"
#include "common/paths.h"
#include "common/random.h"
#include "engine/lab/evaluation/trials.h"
#include "engine/policy/recover.h"

namespace set {

namespace {

TrialSetup setup() {
  return load_trial_setup(project_root());
}

// A robot lying still, rolled by roll (rad, + = right side down), legs folded.
RobotView lying(double roll, const RecoverConfig& c) {
  RobotView v;
  v.omega.setZero();
  v.velocity.setZero();
  v.gravity = {0, -std::sin(roll), -std::cos(roll)};
  for (int leg = 0; leg < kNumLegs; ++leg) {
    v.q[leg] = {0, c.fold_pose[1], c.fold_pose[2]};
    v.qd[leg].setZero();
    v.foot[leg].setZero();
  }
  v.roll = std::atan2(-v.gravity.y(), -v.gravity.z());
  v.upright = -v.gravity.z();
  v.height = 0.1;
  return v;
}

// Runs the state on a fixed view for seconds, or until it reaches phase; returns the last targets.
JointTargets run_for(Recover& recover, const RobotView& view, double& time, double seconds,
                     std::optional<Recover::Phase> until = std::nullopt) {
  Command command;
  ImuExtension imu;
  Observation o;  // Recover reads the view only
  Privileged estimate;
  JointTargets targets;
  for (double end = time + seconds; time < end; time += 0.002) {
    if (until && recover.phase() == *until) break;
    PolicyTick tick{view, command, imu, 0.002, time, o, estimate};
    targets = recover.run(tick);
  }
  return targets;
}

// Runs until the state decides (leaves Fold and Hold); returns whether the left legs push.
bool decide_push_left(Recover& recover, const RobotView& view, double& time, const RecoverConfig& c) {
  for (int i = 0; i < 5000 && (recover.phase() == Recover::Phase::Fold || recover.phase() == Recover::Phase::Hold); ++i)
    run_for(recover, view, time, 0.002);
  EXPECT_EQ(recover.phase(), Recover::Phase::Reach);
  // Most of the way through Reach the pushing side's hips are near push_reach's, the other's lower.
  auto targets = run_for(recover, view, time, 0.7 * c.reach_time);
  return targets.q[3 * 1 + 1] > targets.q[3 * 0 + 1];
}

}  // namespace

TEST(ResetPolicy, LyingOnTheRightSideRollsWithTheRightLegs) {
  RecoverConfig c = setup().policy.recover;
  Recover recover(c);
  RobotView view = lying(2.1, c);  // right side down, half on the back
  recover.enter(view);
  ASSERT_GT(c.push_reach[1], c.other_reach[1]);
  double time = 0;
  EXPECT_FALSE(decide_push_left(recover, view, time, c));
  EXPECT_EQ(recover.attempts(), 1);
}

TEST(ResetPolicy, LyingUprightStandsUpWithoutRolling) {
  RecoverConfig c = setup().policy.recover;
  Recover recover(c);
  RobotView view = lying(0.2, c);
  recover.enter(view);
  double time = 0;
  run_for(recover, view, time, 3.0, Recover::Phase::Done);
  EXPECT_EQ(recover.phase(), Recover::Phase::Done);
  EXPECT_EQ(recover.attempts(), 0);
  EXPECT_LT(time, c.fold_time + c.hold_max);  // decided as soon as it lay still, not after the longest hold
}

TEST(ResetPolicy, WaitsForTheBodyToLieStillBeforeRolling) {
  RecoverConfig c = setup().policy.recover;
  Recover recover(c);
  RobotView view = lying(-2.1, c);
  view.omega = {3.0, 0, 0};  // still tumbling
  recover.enter(view);
  double time = 0;
  run_for(recover, view, time, 3.0, Recover::Phase::Reach);
  EXPECT_GE(time, c.fold_time + c.hold_max - 0.01);
  Recover still(c);
  RobotView at_rest = lying(-2.1, c);
  still.enter(at_rest);
  double still_time = 0;
  run_for(still, at_rest, still_time, 3.0, Recover::Phase::Reach);
  EXPECT_EQ(still.phase(), Recover::Phase::Reach);
  EXPECT_LT(still_time, c.fold_time + c.still_time + 0.05);
}

TEST(ResetPolicy, ARollThatDidNotTurnTheBodyIsRetriedFromTheOtherSide) {
  RecoverConfig c = setup().policy.recover;
  Recover recover(c);
  RobotView view = lying(-2.1, c);  // left side down, half on the back
  recover.enter(view);
  double time = 0;
  EXPECT_TRUE(decide_push_left(recover, view, time, c));
  run_for(recover, view, time, 3.0, Recover::Phase::Hold);  // the body did not turn
  EXPECT_FALSE(decide_push_left(recover, view, time, c));
  EXPECT_EQ(recover.attempts(), 2);
  // A roll that did turn the body (from near the back to the side) keeps the low side.
  Recover moved(c);
  RobotView before = lying(-2.8, c);
  moved.enter(before);
  double t = 0;
  EXPECT_TRUE(decide_push_left(moved, before, t, c));
  run_for(moved, before, t, 3.0, Recover::Phase::Hold);
  EXPECT_TRUE(decide_push_left(moved, view, t, c));
}

// A failed flip leaves the robot on its back in whatever state it was in: the trigger fires
// from there and the reset policy stands it up.
TEST(ResetPolicy, StandsUpFromLyingOnTheBackWithin8s) {
  auto s = setup();
  for (int i = 0; i < 3; ++i) {
    Episode episode(s.engine, s.policy);
    episode.add_builtin_estimator("truth");
    episode.reset(derive_seed("test-recover-back", 1, i), InitialPose::Back, StateId::Locomotion);
    bool triggered = false, stood = false;
    const FallRule& fall = trial_rules(s.engine.root).fall;
    while (episode.sim().time() < 8.0 && !stood) {
      episode.tick();
      triggered = triggered || episode.policy().reset_triggered_this_tick();
      stood = triggered && episode.policy().state() == StateId::Locomotion && !has_fallen(episode.sim(), fall) &&
              episode.sim().truth().h > 0.2;
    }
    EXPECT_TRUE(triggered) << i;
    EXPECT_TRUE(stood) << i << ": still " << episode.policy().state_name() << " after 8 s";
  }
}

// Eval seed 1, fall trials 50, 68, 71, 77, 83 and 93: an earlier tuning of the reset policy
// rocked these between side and back past 8 s.
TEST(ResetPolicy, StandsUpAfterTheFallsThatRockedItBetweenSideAndBack) {
  auto s = setup();
  const std::vector<int> trials{50, 68, 71, 77, 83, 93};
  std::vector<RecoveryResult> results(trials.size());
  parallel_for(static_cast<int>(trials.size()), 2,
               [&](int i) { results[i] = run_fall_recovery_trial(s, derive_seed("eval-fall", 1, trials[i])); });
  for (size_t i = 0; i < trials.size(); ++i) {
    EXPECT_TRUE(results[i].fell) << trials[i];
    EXPECT_TRUE(results[i].triggered) << trials[i];
    EXPECT_TRUE(results[i].stood) << trials[i] << ": took " << results[i].time_to_stand << " s";
  }
}

TEST(ResetPolicy, ConfigErrorsNameTheFileAndTheKey) {
  auto dir = std::filesystem::temp_directory_path() / "set-recover-config-test";
  std::filesystem::create_directories(dir);
  auto file = dir / "recover.json";
  RecoverConfig c;
  save_recover_config(c, file);
  auto round_trip = load_recover_config(file);
  EXPECT_EQ(round_trip.to_vector(), c.to_vector());
  EXPECT_DOUBLE_EQ(round_trip.hold_max, c.hold_max);
  EXPECT_EQ(round_trip.catch_pose, c.catch_pose);
  std::string text;
  {
    std::ifstream in(file);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto pos = text.find("\"still_rate\"");
  ASSERT_NE(pos, std::string::npos);
  std::ofstream(file) << text.substr(0, pos) + "\"still_rate\": -1," + text.substr(text.find('\n', pos) + 1);
  try {
    load_recover_config(file);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    std::string what = e.what();
    EXPECT_NE(what.find("recover.json"), std::string::npos) << what;
    EXPECT_NE(what.find("still_rate"), std::string::npos) << what;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace set
