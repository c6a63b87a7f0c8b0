// Policy I acceptance rows at small N (the full table: set-inspector eval --suite locomotion).
#include <gtest/gtest.h>

#include "common/paths.h"
#include "common/random.h"
#include "engine/lab/evaluation/trials.h"
#include "engine/lab/tuning/recover_objective.h"

namespace set {

namespace {
TrialSetup setup(const std::string& estimator = "truth") {
  return load_trial_setup(project_root(), estimator);
}
Command command(double vx, double vy, double yaw_rate) {
  Command c;
  c.vx = vx;
  c.vy = vy;
  c.yaw_rate = yaw_rate;
  return c;
}
}  // namespace

TEST(Trot, TracksForwardCommandsWithin10cmPerS) {
  auto s = setup();
  for (double vx : {-1.0, 0.5, 1.5}) {
    auto r = run_tracking_trial(s, command(vx, 0, 0), derive_seed("test-tracking", 1, static_cast<uint64_t>(vx * 10 + 20)));
    EXPECT_FALSE(r.fell) << vx;
    EXPECT_LT(r.rmse_vx, 0.10) << vx;
  }
}

TEST(Trot, TracksLateralCommandsWithin10cmPerS) {
  auto s = setup();
  for (double vy : {-0.5, 0.5}) {
    auto r = run_tracking_trial(s, command(0.3, vy, 0), derive_seed("test-tracking-y", 1, vy > 0));
    EXPECT_FALSE(r.fell);
    EXPECT_LT(r.rmse_vy, 0.10) << vy;
  }
}

TEST(Trot, TracksYawRateWithin015RadPerS) {
  auto s = setup();
  for (double wz : {-2.0, 1.0}) {
    auto r = run_tracking_trial(s, command(0.3, 0, wz), derive_seed("test-tracking-yaw", 1, wz > 0));
    EXPECT_FALSE(r.fell);
    EXPECT_LT(r.rmse_yaw, 0.15) << wz;
  }
}

TEST(Trot, WithoutAnEstimatorTracksAtLeastTwiceWorse) {
  auto truth = run_tracking_trial(setup("truth"), command(1.0, 0, 0), 77);
  auto none = run_tracking_trial(setup("none"), command(1.0, 0, 0), 77);
  EXPECT_GT(none.rmse_vx, 2 * truth.rmse_vx);
}

TEST(Trot, SurvivesPushesAtTheBarMagnitudes) {
  auto s = setup();
  const std::array<std::array<double, 3>, 4> pushes{{{1.0, 0, 0}, {-1.0, 0, 0}, {0, 0.6, 0}, {0, -0.6, 0}}};
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(run_push_trial(s, pushes[i], derive_seed("test-push", 1, i)).survived) << i;
}

TEST(Trot, RandomizedEpisodesHaveNoFallsAndNoFalseResets) {
  auto s = setup();
  std::vector<EpisodeResult> results(4);
  parallel_for(4, 2, [&](int i) { results[i] = run_random_episode(s, derive_seed("test-episode", 1, i)); });
  for (const auto& r : results) {
    EXPECT_FALSE(r.fell);
    EXPECT_EQ(r.false_resets, 0);
  }
}

TEST(ResetPolicy, StandsUpFromTheSideAndFromTheBackWithin8s) {
  auto s = setup();
  for (InitialPose pose : {InitialPose::Side, InitialPose::Back}) {
    auto trial = recover_trial(s, s.policy.recover, pose, derive_seed("test-recover", 1, static_cast<int>(pose)), 8.0);
    EXPECT_GE(trial.time_to_stand, 0.0) << static_cast<int>(pose);
  }
}

TEST(ResetPolicy, StrongPushFallTriggersTheResetAndTheRobotStands) {
  auto s = setup();
  for (int i = 0; i < 2; ++i) {
    auto r = run_fall_recovery_trial(s, derive_seed("test-fall", 1, i));
    EXPECT_TRUE(r.fell);
    EXPECT_TRUE(r.triggered);
    EXPECT_TRUE(r.stood) << "took " << r.time_to_stand << " s";
  }
}

TEST(Command, OutOfRangeCommandsAreClampedAndReported) {
  Command c = command(-3.0, 1.0, 0.5);
  std::string what = clamp_command(c);
  EXPECT_DOUBLE_EQ(c.vx, -1.0);
  EXPECT_DOUBLE_EQ(c.vy, 0.6);
  EXPECT_DOUBLE_EQ(c.yaw_rate, 0.5);
  EXPECT_NE(what.find("vx"), std::string::npos);
  EXPECT_NE(what.find("vy"), std::string::npos);
  Command fine = command(1.0, 0.1, -1.0);
  EXPECT_EQ(clamp_command(fine), "");
}

TEST(Command, FastTurnsAndFastSidestepsStayInsideTheEnvelope) {
  CommandRange range;
  Command c = command(2.0, -0.6, 2.0);
  std::string what = clamp_command(c, range);
  EXPECT_DOUBLE_EQ(c.vx, 2.0);
  EXPECT_DOUBLE_EQ(c.vy, -0.3);                         // half the lateral range at 2 m/s
  EXPECT_DOUBLE_EQ(c.yaw_rate, range.centripetal / 2.0);  // |vx·ω| within the centripetal limit
  EXPECT_NE(what.find("yaw_rate"), std::string::npos);
}

}  // namespace set
