// Time travel in the live session: the review shows a stored tick (pose, truth, every estimate)
// with the sim paused, steps tick by tick and refuses times outside the history; a fork replays
// the episode from its seed and events and reaches the forked tick in exactly the recorded state,
// at the history's oldest and newest ticks and over pushes, skill requests and estimator switches.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "common/paths.h"
#include "engine/live/session/session.h"
#include "tests/live/manual_clock.h"

namespace set::session {
namespace {

using namespace std::chrono_literals;

// A session whose sim moves only by step requests (and a fork's replay): the clock never moves.
struct Stepped {
  std::shared_ptr<test::ManualClock> clock = std::make_shared<test::ManualClock>();
  std::unique_ptr<Session> session;
  explicit Stepped(double history_seconds = 60) {
    EngineConfig engine = load_engine_config(project_root());
    SessionOptions options;
    options.clock = clock;
    options.history_seconds = history_seconds;
    session = std::make_unique<Session>(engine, policy_config_for(engine), std::vector<std::string>{"truth", "none"},
                                        options);
    const uint64_t paused = session->pause();  // queued before the sim thread starts: not one tick runs first
    session->start();
    EXPECT_TRUE(session->wait_applied(paused, 10s));
  }
  void run(double seconds) {
    const int ticks = static_cast<int>(std::lround(seconds / session->policy_dt()));
    for (int done = 0; done < ticks; done += Limits::kStepTicksMax)
      ASSERT_TRUE(session->wait_applied(session->step(std::min(Limits::kStepTicksMax, ticks - done)), 120s));
  }
  HistoryFrame recorded(double t) const {
    HistoryFrame f;
    EXPECT_TRUE(session->history().nearest(session->status().episode, t, 0, f));
    return f;
  }
  // Forks at t and waits (on the session's pose condition) until the replay went live.
  ForkProgress fork(double t, const std::string& estimator = "") {
    session->fork(t, estimator);
    for (int waits = 0; waits < 20000; ++waits) {
      ForkProgress p = session->fork_progress();
      if (p.finished && !p.active) return p;
      session->wait_pose(session->status().pose_seq, 10ms);
    }
    ADD_FAILURE() << "the fork did not finish";
    return {};
  }
};

void expect_same_tick(const HistoryFrame& a, const HistoryFrame& b) {
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.qpos, b.qpos);
  EXPECT_EQ(a.truth.as_array(), b.truth.as_array());
  ASSERT_EQ(a.estimates.size(), b.estimates.size());
  for (size_t i = 0; i < a.estimates.size(); ++i) EXPECT_EQ(a.estimates[i].as_array(), b.estimates[i].as_array());
  EXPECT_EQ(a.driver, b.driver);
  EXPECT_EQ(a.state, b.state);
}

TEST(Review, ShowsTheStoredTickWithTheSimPausedAndStepsTickByTick) {
  Stepped s;
  s.run(2.0);
  const double live_time = s.session->status().scenario_time;
  const HistoryFrame want = s.recorded(1.0);
  HistoryFrame f = s.session->review(1.004);  // the nearest tick: 1.00 s
  expect_same_tick(f, want);
  SessionStatus st = s.session->status();
  EXPECT_TRUE(st.reviewing);
  EXPECT_TRUE(st.paused);
  EXPECT_EQ(st.review_time, want.time);
  EXPECT_EQ(st.scenario_time, live_time) << "reviewing does not move the sim";
  PoseSnapshot pose = s.session->pose();
  EXPECT_TRUE(pose.reviewed);
  EXPECT_EQ(pose.qpos, want.qpos);
  EXPECT_EQ(pose.scenario_time, want.time);
  EXPECT_EQ(pose_overlay(pose),
            "t " + std::string(want.time < 1.005 ? "1.00" : "1.01") + " s  " + state_name(want.state));

  EXPECT_NEAR(s.session->review(std::nullopt, 1).time, want.time + 0.02, 1e-9);  // one estimator tick on
  EXPECT_NEAR(s.session->review(std::nullopt, -2).time, want.time - 0.02, 1e-9);
  const HistorySpan span = s.session->review_span();
  EXPECT_EQ(s.session->review(span.to + 0.009, 0).time, span.to) << "within half a tick of the end";
  EXPECT_THROW(s.session->review(span.to + 0.011), std::invalid_argument);
}

TEST(Review, TimesOutsideTheHistoryAreRefusedNamingT) {
  Stepped s;
  s.run(0.5);
  for (double t : {-1.0, 0.6, 1e9, std::nan(""), static_cast<double>(INFINITY)}) {
    try {
      s.session->review(t);
      ADD_FAILURE() << "t = " << t << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("t:", 0), 0u) << e.what();
    }
    EXPECT_THROW(s.session->fork(t), std::invalid_argument) << t;
  }
  EXPECT_THROW(s.session->fork(0.2, "kf"), Unavailable);  // not loaded here
  EXPECT_THROW(s.session->fork(0.2, "nonsense"), std::invalid_argument);
}

TEST(Review, AResumeOrAStepShowsTheLiveRunAgain) {
  Stepped s;
  s.run(1.0);
  s.session->review(0.5);
  const double live = s.session->status().scenario_time;
  ASSERT_TRUE(s.session->wait_applied(s.session->step(1), 10s));
  EXPECT_FALSE(s.session->status().reviewing);
  EXPECT_FALSE(s.session->pose().reviewed);
  EXPECT_NEAR(s.session->pose().scenario_time, live + s.session->policy_dt(), 1e-9);
  s.session->review(0.5);
  ASSERT_TRUE(s.session->wait_applied(s.session->resume(), 10s));
  EXPECT_FALSE(s.session->status().reviewing);
}

// A command, a push, a skill request and two estimator switches before the fork's tick.
TEST(Fork, ReplaysTheEpisodeToTheForkedTickBitForBit) {
  Stepped s;
  Session& session = *s.session;
  s.run(1.5);
  ASSERT_TRUE(session.wait_applied(session.set_command(0.5, 0.1, 0.2), 10s));
  s.run(1.0);
  ASSERT_TRUE(session.wait_applied(session.push(PushRequest{.magnitude = 0.5, .direction = {0, 1, 0}}), 10s));
  s.run(0.7);
  ASSERT_TRUE(session.wait_applied(session.set_estimator("none"), 10s));
  s.run(0.3);
  ASSERT_TRUE(session.wait_applied(session.request_skill(Skill::Jump, std::nullopt), 10s));
  s.run(0.9);
  ASSERT_TRUE(session.wait_applied(session.set_estimator("truth"), 10s));
  s.run(1.0);
  const uint64_t episode = session.status().episode;
  std::vector<HistoryFrame> before;
  for (double t : {0.5, 2.6, 3.3, 4.2, 4.4}) before.push_back(s.recorded(t));
  const size_t markers = session.history().markers(episode).size();
  EXPECT_GE(markers, 4u) << "push, two switches and the jump are on the timeline";

  ForkProgress p = s.fork(4.4, "none");
  EXPECT_TRUE(p.identical);
  EXPECT_EQ(p.until, before.back().time);
  EXPECT_EQ(p.driver, "none");
  SessionStatus st = session.status();
  EXPECT_GT(st.episode, episode);
  EXPECT_FALSE(st.paused) << "a fork goes on live";
  EXPECT_EQ(st.driver, "none");
  for (const HistoryFrame& want : before) expect_same_tick(s.recorded(want.time), want);
  // The forked episode's log: the original events, then the switch made at the fork.
  nlohmann::json events = session.scenario()["events"];
  ASSERT_GE(events.size(), 5u);
  EXPECT_EQ(events.back()["type"], "estimator");
  EXPECT_EQ(events.back()["name"], "none");
  EXPECT_NEAR(events.back()["t"].get<double>(), p.until, 1e-4);
}

// "Save as scenario" after a fork holds the original events up to the fork and the new ones after:
// loading it replays the whole forked run.
TEST(Fork, ItsScenarioReproducesTheForkedRun) {
  Stepped s;
  Session& session = *s.session;
  s.run(1.0);
  ASSERT_TRUE(session.wait_applied(session.set_command(0.5, 0, 0), 10s));
  s.run(1.0);
  ASSERT_TRUE(s.fork(1.5, "none").identical);
  ASSERT_TRUE(session.wait_applied(session.pause(), 10s));
  ASSERT_TRUE(session.wait_applied(session.set_command(0.2, 0.1, 0), 10s));
  s.run(1.0);
  const HistoryFrame want = s.recorded(session.review_span().to);
  const nlohmann::json scenario = session.scenario();
  ASSERT_TRUE(session.wait_applied(session.load_scenario(scenario), 10s));
  s.run(want.time);
  expect_same_tick(s.recorded(want.time), want);
  EXPECT_EQ(session.status().driver, "none");
}

TEST(Fork, AtTheHistorysOldestAndNewestTicks) {
  Stepped s(1.0);  // one second of history, so three seconds of run wrap it
  s.run(1.0);
  ASSERT_TRUE(s.session->wait_applied(s.session->set_command(0.4, 0, 0), 10s));
  s.run(2.0);
  HistorySpan span = s.session->review_span();
  ASSERT_EQ(span.count, 50u);
  EXPECT_NEAR(span.to - span.from, 0.98, 1e-9);
  EXPECT_NEAR(span.to, s.session->status().scenario_time, 0.02);
  const HistoryFrame oldest = s.recorded(span.from), newest = s.recorded(span.to);
  EXPECT_TRUE(s.fork(span.from).identical);
  expect_same_tick(s.recorded(span.from), oldest);

  // The fork runs live from its tick: step it on to the old newest tick's time, then fork there.
  ASSERT_TRUE(s.session->wait_applied(s.session->pause(), 10s));
  s.run(newest.time - s.session->status().scenario_time);
  expect_same_tick(s.recorded(newest.time), newest);
  EXPECT_TRUE(s.fork(newest.time).identical);
  expect_same_tick(s.recorded(newest.time), newest);
}

}  // namespace
}  // namespace set::session
