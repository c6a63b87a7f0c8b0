// The state history behind the review and "save the last seconds": a preallocated ring that wraps,
// keeps time order, hands out the last N seconds and the entry nearest a time; the live session
// fills it with one entry per estimator tick, with what the review and the overlay show.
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

HistoryFrame shape(int nq) {
  HistoryFrame f;
  f.qpos.assign(static_cast<size_t>(nq), 0.0);
  f.estimates.assign(2, Privileged{});
  return f;
}

HistoryFrame frame_at(int k, int nq, double fps, uint64_t episode = 0) {
  HistoryFrame f = shape(nq);
  f.episode = episode;
  f.qpos[0] = k;
  f.time = k / fps;
  f.command.vx = 0.01 * k;
  std::snprintf(f.event.data(), f.event.size(), "event %d", k);
  return f;
}

TEST(StateHistory, HoldsSecondsTimesRateEntriesPreallocated) {
  StateHistory h(shape(19), 50, 60);
  EXPECT_EQ(h.capacity(), 3000u);
  EXPECT_EQ(h.size(), 0u);
  EXPECT_DOUBLE_EQ(h.max_seconds(), 60.0);
  std::vector<HistoryFrame> out;
  EXPECT_EQ(h.last(20, out), 0u);
  EXPECT_TRUE(out.empty());
}

TEST(StateHistory, BeforeItIsFullReturnsWhatItHasOldestFirst) {
  StateHistory h(shape(3), 10, 2);  // 20 frames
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
  StateHistory h(shape(3), 10, 2);  // 20 frames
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
  StateHistory h(shape(3), 10, 2);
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
  StateHistory h(shape(2), 10, 1);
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
  EXPECT_THROW(StateHistory(shape(0), 50, 60), std::invalid_argument);
  EXPECT_THROW(StateHistory(shape(19), 0, 60), std::invalid_argument);
  EXPECT_THROW(StateHistory(shape(19), 50, -1), std::invalid_argument);
}

// 60 s at 50 Hz: the ring wraps at 3000 entries and still finds every kept tick by its time.
TEST(StateHistory, WrapsAtSixtySecondsAndFindsTheTickNearestATime) {
  StateHistory h(shape(3), 50, 60);
  for (int k = 0; k < 3000 + 730; ++k) h.record(frame_at(k, 3, 50));
  HistorySpan span = h.span(0);
  EXPECT_EQ(span.count, 3000u);
  EXPECT_DOUBLE_EQ(span.from, 730 / 50.0);  // the oldest 730 were overwritten
  EXPECT_DOUBLE_EQ(span.to, 3729 / 50.0);
  HistoryFrame f;
  ASSERT_TRUE(h.nearest(0, 20.009, 0, f));
  EXPECT_EQ(f.qpos[0], 1000);  // 20.0 s is nearer than 20.02 s
  ASSERT_TRUE(h.nearest(0, 20.011, 0, f));
  EXPECT_EQ(f.qpos[0], 1001);
  ASSERT_TRUE(h.nearest(0, 20.0, -3, f));
  EXPECT_EQ(f.qpos[0], 997);
  ASSERT_TRUE(h.nearest(0, 0.0, 0, f));  // before the oldest: the oldest
  EXPECT_EQ(f.qpos[0], 730);
  ASSERT_TRUE(h.nearest(0, 14.6, -5, f));  // stepping past an end stops there
  EXPECT_EQ(f.qpos[0], 730);
  ASSERT_TRUE(h.nearest(0, 1e9, 5, f));
  EXPECT_EQ(f.qpos[0], 3729);
  EXPECT_FALSE(h.nearest(1, 20, 0, f));  // no entry of episode 1
  EXPECT_EQ(h.span(1).count, 0u);
}

TEST(StateHistory, AnEpisodesEntriesAreTheNewestAndCarryTheirMarkers) {
  StateHistory h(shape(3), 10, 2);
  for (int k = 0; k < 8; ++k) h.record(frame_at(k, 3, 10, 4));
  for (int k = 0; k < 5; ++k) {
    HistoryFrame f = frame_at(k, 3, 10, 5);
    if (k == 2) {
      f.marks = kMarkSkill | kMarkFall;
      std::snprintf(f.mark_text.data(), f.mark_text.size(), "jump; fell");
    }
    h.record(f);
  }
  EXPECT_EQ(h.span(4).count, 0u);  // an older episode is not this episode's history
  HistorySpan span = h.span(5);
  EXPECT_EQ(span.count, 5u);
  EXPECT_DOUBLE_EQ(span.to, 0.4);
  std::vector<HistoryMarker> m = h.markers(5);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_DOUBLE_EQ(m[0].time, 0.2);
  EXPECT_EQ(m[0].marks, kMarkSkill | kMarkFall);
  EXPECT_EQ(m[0].text, "jump; fell");
  HistoryFrame f;
  ASSERT_TRUE(h.nearest(5, -3, -1, f));  // clamped to this episode's first entry
  EXPECT_EQ(f.episode, 5u);
  EXPECT_EQ(f.qpos[0], 0);
}

std::unique_ptr<Session> make_session() {
  EngineConfig engine = load_engine_config(project_root());
  return std::make_unique<Session>(engine, policy_config_for(engine), std::vector<std::string>{"truth", "none"},
                                   SessionOptions{});
}

// Stepping while paused: exactly `ticks` policy ticks, so the entries they add are known.
TEST(SessionHistory, RecordsOneEntryPerEstimatorTick) {
  auto s = make_session();
  s->start();
  ASSERT_TRUE(s->wait_applied(s->pause(), 10s));
  const size_t before = s->history().size();
  const int ticks = static_cast<int>(std::lround(1.0 / s->policy_dt()));  // one second of sim time
  ASSERT_TRUE(s->wait_applied(s->step(ticks), 60s));
  const long added = static_cast<long>(s->history().size() - before);
  EXPECT_EQ(added, 50);
  std::vector<HistoryFrame> out;
  s->history().last(1.0, out);
  ASSERT_EQ(out.size(), 50u);
  for (size_t i = 1; i < out.size(); ++i) {
    EXPECT_NEAR(out[i].time - out[i - 1].time, 0.02, 1e-9) << i;
    EXPECT_EQ(out[i].qpos.size(), static_cast<size_t>(s->model()->nq));
    EXPECT_EQ(out[i].estimates.size(), 2u);
    EXPECT_EQ(out[i].driver, 0);  // truth drives
    EXPECT_EQ(out[i].driver_estimate().h, out[i].truth.h);
  }
  EXPECT_NEAR(out.back().time, s->status().scenario_time, 0.02);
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
