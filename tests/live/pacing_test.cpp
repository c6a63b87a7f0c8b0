// The live session's pacing against a clock the test moves: a tick is due once the wall clock
// has passed its sim time over the speed, a lag of more than 0.1 s is dropped rather than caught
// up in a burst, and the real-time factor is measured over windows of at least 0.5 s.
#include "engine/live/session/pacing.h"

#include <gtest/gtest.h>

#include "tests/live/manual_clock.h"

namespace set::session {
namespace {

using namespace std::chrono_literals;

struct Clocked {
  std::shared_ptr<test::ManualClock> clock = std::make_shared<test::ManualClock>();
  Pacing pacing{clock, 1.0};
};

TEST(Pacing, ATickIsDueOnceTheWallClockPassedItsSimTimeOverTheSpeed) {
  Clocked c;
  c.pacing.set_speed(0.5, 0.0);
  const auto anchor = c.clock->now();
  EXPECT_FALSE(c.pacing.wait_for_tick(0.0)) << "the first tick is due at once";
  auto wake = c.pacing.wait_for_tick(0.25);
  ASSERT_TRUE(wake);
  EXPECT_EQ(*wake, anchor + 500ms) << "0.25 s of sim time at half speed: 0.5 s of wall time";
  c.clock->advance(499ms);
  EXPECT_TRUE(c.pacing.wait_for_tick(0.25));
  c.clock->advance(1ms);
  EXPECT_FALSE(c.pacing.wait_for_tick(0.25));
}

TEST(Pacing, MoreThanATenthOfASecondBehindItRunsOnFromNow) {
  Clocked c;
  c.pacing.restart(0.0);
  c.clock->advance(90ms);
  EXPECT_FALSE(c.pacing.wait_for_tick(0.0625));  // 27.5 ms behind: caught up tick by tick
  EXPECT_FALSE(c.pacing.wait_for_tick(0.085)) << "still on the first anchor";
  c.clock->advance(1s);
  const auto now = c.clock->now();
  EXPECT_FALSE(c.pacing.wait_for_tick(0.125));  // 0.965 s behind: anchored anew at sim time 0.125, now
  auto wake = c.pacing.wait_for_tick(0.25);
  ASSERT_TRUE(wake) << "no burst: the next tick waits for its own time";
  EXPECT_EQ(*wake, now + 125ms);
}

TEST(Pacing, TheRealTimeFactorIsMeasuredOverHalfASecondAndShowsZeroWhilePaused) {
  Clocked c;
  c.pacing.restart(0.0);
  c.clock->advance(250ms);
  c.pacing.ticked(0.5);
  EXPECT_EQ(c.pacing.real_time_factor(), 0.0) << "a window shorter than 0.5 s is not measured";
  c.clock->advance(250ms);
  c.pacing.ticked(1.0);
  EXPECT_DOUBLE_EQ(c.pacing.real_time_factor(), 2.0);
  EXPECT_DOUBLE_EQ(c.pacing.shown_real_time_factor(), 2.0);
  c.pacing.pause();
  EXPECT_TRUE(c.pacing.paused());
  EXPECT_EQ(c.pacing.shown_real_time_factor(), 0.0);
  // Resumed: the window starts at the resume, not at the last measurement.
  c.clock->advance(10s);
  c.pacing.resume(1.0);
  EXPECT_FALSE(c.pacing.paused());
  c.clock->advance(500ms);
  c.pacing.ticked(1.25);
  EXPECT_DOUBLE_EQ(c.pacing.real_time_factor(), 0.5);
  EXPECT_FALSE(c.pacing.wait_for_tick(1.25)) << "due: 0.25 s of sim time in 0.5 s of wall time";
  EXPECT_TRUE(c.pacing.wait_for_tick(1.75));
}

TEST(Pacing, RunFromUnpausesAndAnchorsAnew) {
  Clocked c;
  c.pacing.pause();
  c.clock->advance(3s);
  c.pacing.run_from(7.0);
  EXPECT_FALSE(c.pacing.paused());
  const auto wake = c.pacing.wait_for_tick(7.5);
  ASSERT_TRUE(wake);
  EXPECT_EQ(*wake, c.clock->now() + 500ms);
}

}  // namespace
}  // namespace set::session
