// An episode's faults: a non-finite estimate faults its estimator and never reaches the policy;
// a divergence puts the robot back at rest with the clock going on. Neither loops.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/robot/episode.h"
#include "tests/robot/non_finite_estimator.h"
#include "tests/robot/test_support.h"

namespace set {
namespace {

std::unique_ptr<Episode> episode_with_bad_driver(int good_updates) {
  const EngineConfig engine = test::nominal_config();
  auto episode = std::make_unique<Episode>(engine, policy_config_for(engine));
  episode->add_builtin_estimator("truth");
  const double h_walk = episode->policy().config().stand.h_walk;
  episode->add_estimator(std::make_unique<test::NonFiniteEstimator>("bad", good_updates, h_walk));
  episode->set_driver(1);
  episode->reset(5);
  return episode;
}

TEST(EpisodeFaults, ANonFiniteEstimateFaultsItsEstimatorOnceAndNothingNonFiniteReachesThePolicy) {
  auto episode = episode_with_bad_driver(25);
  const double hz = episode->sim().config().sim.estimator_hz;
  Privileged before_fault;
  while (episode->sim().time() < 2.0) {
    if (episode->tick()) {
      const TelemetryRow& row = episode->last_row();
      for (const auto& e : row.estimates) ASSERT_TRUE(e.finite()) << "t " << row.time;
      if (!episode->driver_faulted()) before_fault = row.estimates[1];
    }
    ASSERT_FALSE(episode->diverged());
  }
  ASSERT_EQ(episode->estimator_faults().size(), 1u);
  const EstimatorFault& fault = episode->estimator_faults()[0];
  EXPECT_EQ(fault.name, "bad");
  EXPECT_EQ(fault.estimator, 1);
  EXPECT_NEAR(fault.time, 25 / hz, 1e-9) << "the 26th estimator tick gave NaN";
  EXPECT_TRUE(episode->faulted(1));
  EXPECT_FALSE(episode->faulted(0));
  EXPECT_EQ(episode->last_row().estimates[1].h, before_fault.h) << "held at its last finite estimate";
  EXPECT_EQ(episode->driver_estimate().h, before_fault.h);
  EXPECT_GE(episode->sim().time(), 2.0) << "time went on";

  episode->reset(5);
  EXPECT_TRUE(episode->estimator_faults().empty());
  EXPECT_FALSE(episode->driver_faulted());
}

TEST(EpisodeFaults, ADivergenceRestartsTheRobotAtRestAndTheClockGoesOn) {
  EngineConfig engine = test::nominal_config();
  engine.sim.divergence_speed = 3.0;  // rad/s: standing up swings the legs faster than that
  Episode episode(engine, policy_config_for(engine));
  episode.add_builtin_estimator("truth");
  episode.reset(5, InitialPose::Side, StateId::StandUp);
  double last_time = 0;
  while (!episode.diverged() && episode.sim().time() < 5.0) {
    episode.tick();
    ASSERT_GE(episode.sim().time(), last_time) << "the clock never goes back";
    last_time = episode.sim().time();
  }
  ASSERT_TRUE(episode.diverged());
  EXPECT_GT(episode.diverged_at(), 0);
  EXPECT_NEAR(episode.sim().time(), episode.diverged_at(), 1e-9);
  EXPECT_EQ(episode.policy().state(), StateId::Locomotion);
  EXPECT_NEAR(episode.sim().truth().h, episode.sim().stand_height(), 0.05) << "put back standing";
  episode.reset(6);
  EXPECT_FALSE(episode.diverged());
  EXPECT_EQ(episode.diverged_at(), -1);
}

}  // namespace
}  // namespace set
