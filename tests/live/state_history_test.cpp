// The state history behind "save the last 20 s": a preallocated ring of video-frame states that
// wraps, keeps time order and hands out the last N seconds; the live session fills it with one
// entry per 1/30 s of sim time, with what the overlay needs.
#include "engine/live/session/state_history.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>

#include "common/paths.h"
#include "engine/live/session/session.h"

namespace set::session {
namespace {

using namespace std::chrono_literals;

HistoryFrame frame_at(int k, int nq, double fps) {
  HistoryFrame f;
  f.qpos.assign(static_cast<size_t>(nq), 0.0);
  f.qpos[0] = k;
  f.time = k / fps;
  f.command.vx = 0.01 * k;
  std::snprintf(f.event.data(), f.event.size(), "event %d", k);
  return f;
}

TEST(StateHistory, HoldsSecondsTimesFpsFramesPreallocated) {
  StateHistory h(19, 30, 20);
  EXPECT_EQ(h.capacity(), 600u);
  EXPECT_EQ(h.size(), 0u);
  EXPECT_DOUBLE_EQ(h.max_seconds(), 20.0);
  std::vector<HistoryFrame> out;
  EXPECT_EQ(h.last(20, out), 0u);
  EXPECT_TRUE(out.empty());
}

TEST(StateHistory, BeforeItIsFullReturnsWhatItHasOldestFirst) {
  StateHistory h(3, 10, 2);  // 20 frames
  for (int k = 0; k < 5; ++k) h.record(frame_at(k, 3, 10));
  std::vector<HistoryFrame> out;
  ASSERT_EQ(h.last(2, out), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(out[k].qpos[0], k);
    EXPECT_EQ(out[k].qpos.size(), 3u);
  }
  EXPECT_DOUBLE_EQ(h.buffered_seconds(), 0.5);
}

TEST(StateHistory, WrapsAndKeepsTimeOrder) {
  StateHistory h(3, 10, 2);  // 20 frames
  for (int k = 0; k < 47; ++k) h.record(frame_at(k, 3, 10));
  EXPECT_EQ(h.size(), 20u);  // the oldest 27 were overwritten
  std::vector<HistoryFrame> out;
  ASSERT_EQ(h.last(2, out), 20u);
  for (size_t i = 0; i < out.size(); ++i) {
    const int k = 27 + static_cast<int>(i);
    EXPECT_EQ(out[i].qpos[0], k) << i;
    EXPECT_DOUBLE_EQ(out[i].time, k / 10.0);
    EXPECT_DOUBLE_EQ(out[i].command.vx, 0.01 * k);
    EXPECT_STREQ(out[i].event.data(), ("event " + std::to_string(k)).c_str());
  }
}

TEST(StateHistory, ReturnsTheLastNSeconds) {
  StateHistory h(3, 10, 2);
  for (int k = 0; k < 33; ++k) h.record(frame_at(k, 3, 10));
  std::vector<HistoryFrame> out;
  ASSERT_EQ(h.last(0.5, out), 5u);  // 0.5 s × 10 fps: the newest five
  EXPECT_EQ(out.front().qpos[0], 28);
  EXPECT_EQ(out.back().qpos[0], 32);
  ASSERT_EQ(h.last(1.04, out), 10u);  // rounded to whole frames
  EXPECT_EQ(out.front().qpos[0], 23);
  ASSERT_EQ(h.last(60, out), 20u);  // more than it holds: all of it
  EXPECT_EQ(out.front().qpos[0], 13);
  EXPECT_EQ(h.last(0, out), 0u);
  EXPECT_EQ(h.last(-1, out), 0u);
  EXPECT_EQ(h.last(std::nan(""), out), 0u);
  h.clear();
  EXPECT_EQ(h.last(1, out), 0u);
}

TEST(StateHistory, RecordCopiesIntoTheSlotAndKeepsNothingOfTheCaller) {
  StateHistory h(2, 10, 1);
  HistoryFrame f = frame_at(1, 2, 10);
  h.record(f);
  f.qpos[0] = 99;  // the caller reuses its frame
  h.record(frame_at(2, 2, 10));
  std::vector<HistoryFrame> out;
  ASSERT_EQ(h.last(1, out), 2u);
  EXPECT_EQ(out[0].qpos[0], 1);
  EXPECT_EQ(out[1].qpos[0], 2);
}

TEST(StateHistory, BadSizesAreRefused) {
  EXPECT_THROW(StateHistory(0, 30, 20), std::invalid_argument);
  EXPECT_THROW(StateHistory(19, 0, 20), std::invalid_argument);
  EXPECT_THROW(StateHistory(19, 30, -1), std::invalid_argument);
}

std::unique_ptr<Session> make_session() {
  EngineConfig engine = load_engine_config(project_root());
  return std::make_unique<Session>(engine, policy_config_for(engine), std::vector<std::string>{"truth", "none"},
                                   SessionOptions{});
}

// Stepping while paused: exactly `ticks` policy ticks, so the entries they add are known.
TEST(SessionHistory, RecordsOneEntryPerVideoFrameOfSimTime) {
  auto s = make_session();
  s->start();
  ASSERT_TRUE(s->wait_applied(s->pause(), 10s));
  const size_t before = s->history().size();
  const int ticks = static_cast<int>(std::lround(1.0 / s->policy_dt()));  // one second of sim time
  ASSERT_TRUE(s->wait_applied(s->step(ticks), 60s));
  const long added = static_cast<long>(s->history().size() - before);
  EXPECT_GE(added, 29);
  EXPECT_LE(added, 31);
  std::vector<HistoryFrame> out;
  s->history().last(1.0, out);
  ASSERT_GE(out.size(), 29u);
  for (size_t i = 1; i < out.size(); ++i) {
    // Each entry is the first tick at or after its frame's time: 1/30 s apart, give or take a tick.
    EXPECT_NEAR(out[i].time - out[i - 1].time, 1.0 / 30, s->policy_dt() + 1e-9) << i;
    EXPECT_EQ(out[i].qpos.size(), static_cast<size_t>(s->model()->nq));
    EXPECT_EQ(out[i].driver, 0);  // truth drives
  }
  EXPECT_NEAR(out.back().time, s->status().scenario_time, 1.0 / 30);
  s->stop();
}

TEST(SessionHistory, EntriesCarryWhatTheOverlayShows) {
  auto s = make_session();
  s->start();
  ASSERT_TRUE(s->wait_applied(s->pause(), 10s));
  ASSERT_TRUE(s->wait_applied(s->set_command(0.4, 0, 0), 10s));
  ASSERT_TRUE(s->wait_applied(s->set_estimator("none"), 10s));
  ASSERT_TRUE(s->wait_applied(s->step(200), 60s));
  std::vector<HistoryFrame> out;
  ASSERT_GT(s->history().last(0.2, out), 0u);
  const HistoryFrame& f = out.back();
  EXPECT_DOUBLE_EQ(f.command.vx, 0.4);
  EXPECT_EQ(s->estimator_names()[static_cast<size_t>(f.driver)], "none");
  EXPECT_STREQ(f.event.data(), "driver -> none");
  EXPECT_GE(f.row_time, 0.0);  // an estimator tick of this episode exists
  EXPECT_GT(f.truth.h, 0.05);  // the trunk is above the floor
  EXPECT_EQ(f.episode, s->status().episode);
  s->stop();
}

TEST(SessionHistory, KeepsFillingAcrossAResetWithTheNewEpisodesNumber) {
  auto s = make_session();
  s->start();
  ASSERT_TRUE(s->wait_applied(s->pause(), 10s));
  ASSERT_TRUE(s->wait_applied(s->step(100), 60s));
  const uint64_t first = s->status().episode;
  ASSERT_TRUE(s->wait_applied(s->reset(), 10s));
  ASSERT_TRUE(s->wait_applied(s->pause(), 10s));
  ASSERT_TRUE(s->wait_applied(s->step(100), 60s));
  std::vector<HistoryFrame> out;
  s->history().last(20, out);
  ASSERT_GE(out.size(), 6u);
  EXPECT_EQ(out.front().episode, first);
  EXPECT_EQ(out.back().episode, s->status().episode);
  EXPECT_GT(out.back().episode, first);
  EXPECT_LT(out.back().time, 1.0);            // the new episode's clock
  EXPECT_STREQ(out.back().event.data(), "");  // the reset cleared the last event
  s->stop();
}

}  // namespace
}  // namespace set::session
