// The live session: requests apply at tick boundaries, pause/step/speed pace the sim, telemetry
// rows come out at the estimator rate, and no burst of bad requests stops the sim thread.
#include "engine/live/session/session.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "common/paths.h"
#include "engine/policy/learned_walk.h"
#include "engine/policy/skill_table.h"
#include "tests/live/manual_clock.h"
#include "tests/robot/non_finite_estimator.h"

namespace set::session {
namespace {

using namespace std::chrono_literals;

// without: skills taken out of the shipped policy (as if their configs/skills/NAME.json were missing).
std::unique_ptr<Session> make_session(SessionOptions options = {}, std::vector<Skill> without = {}) {
  EngineConfig engine = load_engine_config(project_root());
  PolicyConfig policy = policy_config_for(engine);
  for (Skill skill : without) (skill == Skill::Backflip ? policy.backflip : policy.sideflip).reset();
  return std::make_unique<Session>(engine, policy, std::vector<std::string>{"truth", "none", "set"},
                                   std::move(options));
}

// Waits (generously) until the sim has reached sim time t, on the session's pose condition.
void wait_sim_time(const Session& s, double t) {
  for (int waits = 0; s.status().scenario_time < t && waits < 3000; ++waits) s.wait_pose(s.status().pose_seq, 10ms);
  ASSERT_GE(s.status().scenario_time, t) << "the sim did not reach t = " << t;
}

// A session paced by a clock the test moves (tests/live/manual_clock.h).
struct Paced {
  std::shared_ptr<test::ManualClock> clock = std::make_shared<test::ManualClock>();
  std::unique_ptr<Session> session;
  Paced() {
    SessionOptions options;
    options.clock = clock;
    session = make_session(options);
    session->start();
    // The sim thread anchors its pacing when it starts: let it, before the clock first moves.
    EXPECT_TRUE(session->wait_applied(session->set_command(0, 0, 0), 10s));
  }
  // Lets `wall` seconds of wall time pass in 20 ms steps; after each the sim, when running at
  // `speed`, catches up to within two ticks before the clock moves on.
  void run_for(double wall, double speed) {
    const double t0 = session->status().time;
    for (int k = 1; k * 0.02 <= wall + 1e-9; ++k) {
      clock->advance(20ms);
      const double due = t0 + speed * k * 0.02 - 2 * session->policy_dt();
      for (int waits = 0; speed > 0 && session->status().time < due && waits < 3000; ++waits)
        session->wait_pose(session->status().pose_seq, 10ms);
    }
  }
  // Two requests applied one after the other: the sim thread has been round its loop since the
  // clock last moved (a running sim would have ticked in between).
  void sync() {
    for (int i = 0; i < 2; ++i) ASSERT_TRUE(session->wait_applied(session->set_command(0, 0, 0), 10s));
  }
};

TEST(Session, ListsLoadedEstimatorsAndMissingOnes) {
  auto s = make_session();
  EXPECT_EQ(s->estimator_names(), (std::vector<std::string>{"truth", "none"}));
  EXPECT_EQ(s->missing_estimators(), (std::vector<std::string>{"set"}));
}

TEST(Session, CommandAppliesAtTheNextTickBoundaryAndShowsInTelemetry) {
  auto s = make_session();
  s->start();
  uint64_t id = s->set_command(0.5, -0.1, 0.3);
  ASSERT_TRUE(s->wait_applied(id, 10s));
  SessionStatus st = s->status();
  EXPECT_DOUBLE_EQ(st.command.vx, 0.5);
  EXPECT_DOUBLE_EQ(st.command.vy, -0.1);
  EXPECT_DOUBLE_EQ(st.command.yaw_rate, 0.3);
  uint64_t last = st.last_sample;
  s->wait_samples(last, 10s);
  auto rows = s->samples_after(last);
  ASSERT_FALSE(rows.empty());
  EXPECT_DOUBLE_EQ(rows.back().command.vx, 0.5);
  EXPECT_GE(rows.back().applied_request, id);
}

TEST(Session, OutOfRangeOrNonFiniteCommandIsRejectedNamingTheField) {
  auto s = make_session();
  try {
    s->set_command(5.0, 0, 0);
    FAIL() << "vx = 5 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vx"), std::string::npos) << e.what();
  }
  EXPECT_THROW(s->set_command(0, NAN, 0), std::invalid_argument);
  EXPECT_THROW(s->set_command(0, 0, INFINITY), std::invalid_argument);
}

TEST(Session, PauseStopsSimTime) {
  Paced p;
  auto& s = p.session;
  p.run_for(0.1, 1.0);
  ASSERT_TRUE(s->wait_applied(s->pause(), 10s));
  double t0 = s->status().time;
  EXPECT_TRUE(s->status().paused);
  p.run_for(1.0, 0);  // a second of wall time while paused
  p.sync();
  EXPECT_EQ(s->status().time, t0);
  ASSERT_TRUE(s->wait_applied(s->resume(), 10s));
  p.run_for(0.1, 1.0);
  EXPECT_NEAR(s->status().time - t0, 0.1, 3 * s->policy_dt()) << "resumed at real time from where it paused";
}

TEST(Session, StepAdvancesExactlyOnePolicyTick) {
  auto s = make_session();
  s->start();
  ASSERT_TRUE(s->wait_applied(s->pause(), 10s));
  SessionStatus before = s->status();
  ASSERT_TRUE(s->wait_applied(s->step(1), 10s));
  SessionStatus after = s->status();
  EXPECT_NEAR(after.time - before.time, s->policy_dt(), 1e-9);
  EXPECT_EQ(after.pose_seq, before.pose_seq + 1);
  EXPECT_TRUE(after.paused);
  ASSERT_TRUE(s->wait_applied(s->step(25), 10s));
  EXPECT_NEAR(s->status().time - after.time, 25 * s->policy_dt(), 1e-9);
}

TEST(Session, AnEstimatorGoneNonFiniteIsShownFailedAndTheSimRunsOn) {
  EngineConfig engine = load_engine_config(project_root());
  const PolicyConfig policy = policy_config_for(engine);
  SessionOptions options;
  options.driver = "bad";
  Session s(engine, policy, {"truth", "bad"}, options, [&](const std::string& name, const Episode&) {
    return std::make_unique<set::test::NonFiniteEstimator>(name, 10, policy.stand.h_walk);
  });
  s.start();
  ASSERT_TRUE(s.wait_applied(s.pause(), 10s));
  const double before = s.status().time;
  ASSERT_TRUE(s.wait_applied(s.step(1000), 10s));  // 10 good estimator ticks, then NaN
  const SessionStatus after = s.status();
  EXPECT_NEAR(after.time - before, 1000 * s.policy_dt(), 1e-9) << "the sim went on";
  EXPECT_EQ(after.faulted_estimators, std::vector<std::string>{"bad"});
  EXPECT_NE(after.last_notice.text.find("estimator bad failed: its estimate is not finite"), std::string::npos)
      << after.last_notice.text;
  EXPECT_NE(after.last_notice.text.find("choose another driver"), std::string::npos) << "it was the driver";
  for (const auto& row : s.samples_after(0))
    for (const auto& e : row.estimates) ASSERT_TRUE(e.finite());
  ASSERT_TRUE(s.wait_applied(s.reset(), 10s));
  EXPECT_TRUE(s.status().faulted_estimators.empty());
}

// An estimator that throws at its 11th update after each reset.
class ThrowingEstimator : public Estimator {
 public:
  void reset() override { updates_ = 0; }
  Privileged update(const Observation&, const ImuExtension&) override {
    if (++updates_ > 10) throw std::runtime_error("estimator exploded");
    return {0.3, 0, 0, 0};
  }
  std::string_view name() const override { return "throws"; }

 private:
  int updates_ = 0;
};

TEST(Session, AnErrorInTheSimThreadStartsANewEpisodeAndTheSessionRunsOn) {
  EngineConfig engine = load_engine_config(project_root());
  Session s(engine, policy_config_for(engine), {"truth", "throws"}, SessionOptions{},
            [](const std::string&, const Episode&) { return std::make_unique<ThrowingEstimator>(); });
  s.start();
  ASSERT_TRUE(s.wait_applied(s.pause(), 10s));
  const uint64_t episode = s.status().episode;
  ASSERT_TRUE(s.wait_applied(s.step(1000), 10s));
  const SessionStatus after = s.status();
  EXPECT_GT(after.episode, episode);
  EXPECT_NE(after.last_notice.text.find("the simulation stopped on an error (estimator exploded)"), std::string::npos)
      << after.last_notice.text;
  ASSERT_TRUE(s.wait_applied(s.set_command(0.2, 0, 0), 10s)) << "it still takes requests";
}

TEST(Session, ADivergenceStartsANewEpisodeAndSaysSo) {
  EngineConfig engine = load_engine_config(project_root());
  engine.sim.divergence_speed = 3.0;  // rad/s: standing up swings the legs faster than that
  Session s(engine, policy_config_for(engine), {"truth"}, SessionOptions{});
  s.start();
  ASSERT_TRUE(s.wait_applied(s.pause(), 10s));
  const uint64_t episode = s.status().episode;
  for (int i = 0; i < 50 && s.status().episode == episode; ++i) ASSERT_TRUE(s.wait_applied(s.step(20), 10s));
  const SessionStatus after = s.status();
  EXPECT_GT(after.episode, episode);
  EXPECT_NE(after.last_notice.text.find("the simulation diverged at "), std::string::npos) << after.last_notice.text;
  EXPECT_NE(after.last_notice.text.find("a new episode began"), std::string::npos);
  for (const auto& row : s.samples_after(0)) EXPECT_EQ(row.episode, after.episode) << "telemetry of the new episode only";
}

TEST(Session, StepWhileRunningPausesFirst) {
  Paced p;
  auto& s = p.session;
  p.run_for(0.04, 1.0);
  ASSERT_TRUE(s->wait_applied(s->step(1), 10s));
  EXPECT_TRUE(s->status().paused);
  double t = s->status().time;
  p.run_for(0.5, 0);
  p.sync();
  EXPECT_EQ(s->status().time, t);
}

// Sim time follows speed × wall time of the session's clock, within a tick or two.
TEST(Session, SpeedFactorPacesSimTimeAgainstWallTime) {
  Paced p;
  auto& s = p.session;
  for (double speed : {0.2, 1.0, 2.0}) {
    ASSERT_TRUE(s->wait_applied(s->set_speed(speed), 10s));
    const double t0 = s->status().time;
    p.run_for(0.6, speed);
    p.sync();
    EXPECT_NEAR(s->status().time - t0, speed * 0.6, 3 * s->policy_dt()) << "speed " << speed;
  }
  EXPECT_THROW(s->set_speed(0.05), std::invalid_argument);
  EXPECT_THROW(s->set_speed(2.5), std::invalid_argument);
  EXPECT_THROW(s->set_speed(NAN), std::invalid_argument);
}

TEST(Session, TelemetryRowsComeAtTheEstimatorRateWithEveryEstimator) {
  auto s = make_session();
  s->start();
  wait_sim_time(*s, 0.5);
  ASSERT_TRUE(s->wait_applied(s->pause(), 10s));
  auto rows = s->samples_after(0);
  double t = s->status().scenario_time;
  EXPECT_NEAR(static_cast<double>(rows.size()), t * 50, 2.0);
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].seq, rows[i - 1].seq + 1);
    EXPECT_NEAR(rows[i].time - rows[i - 1].time, 0.02, 1e-9);
  }
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.back().estimates.size(), 2u);
  EXPECT_EQ(rows.back().latency_us.size(), 2u);
  EXPECT_NEAR(rows.back().estimates[0].h, rows.back().truth.h, 1e-12);  // "truth" is the truth
  auto newest = s->samples_after(rows[rows.size() - 3].seq);
  EXPECT_EQ(newest.size(), 2u);
  EXPECT_EQ(s->samples_after(0, 5).size(), 5u);
}

TEST(Session, ResetStartsANewEpisodeWithTheSeedAndClearsTelemetry) {
  auto s = make_session();
  s->start();
  wait_sim_time(*s, 0.1);
  uint64_t episode = s->status().episode;
  ASSERT_TRUE(s->wait_applied(s->reset(42), 10s));
  SessionStatus st = s->status();
  EXPECT_EQ(st.seed, 42u);
  EXPECT_EQ(st.episode, episode + 1);
  EXPECT_LT(st.scenario_time, 0.1);
  for (const auto& row : s->samples_after(0)) EXPECT_EQ(row.episode, episode + 1);
}

TEST(Session, EstimatorSwitchByNameAndUnknownNamesAreRefused) {
  auto s = make_session();
  s->start();
  ASSERT_TRUE(s->wait_applied(s->set_estimator("none"), 10s));
  EXPECT_EQ(s->status().driver, "none");
  EXPECT_THROW(s->set_estimator("set"), Unavailable);  // a known estimator without weights here
  EXPECT_THROW(s->set_estimator("bogus"), std::invalid_argument);
  EXPECT_EQ(s->status().driver, "none");
}

TEST(Session, SkillsThePolicyLacksAnswerNotAvailableNamingTheSkill) {
  auto s = make_session({}, {Skill::Backflip, Skill::Sideflip});
  EXPECT_TRUE(s->skill_available(Skill::Jump));
  for (Skill skill : {Skill::Backflip, Skill::Sideflip}) {
    EXPECT_FALSE(s->skill_available(skill)) << skill_name(skill);
    try {
      s->request_skill(skill, std::nullopt);
      ADD_FAILURE() << skill_name(skill) << " was accepted by a policy without it";
    } catch (const Unavailable& e) {
      EXPECT_NE(std::string(e.what()).find(skill_name(skill)), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(s->request_skill(Skill::Backflip, 5.0), std::invalid_argument);  // range checked first
}

TEST(Session, SkillsFromThePolicyAreExactlyThoseThePolicyHas) {
  auto s = make_session();
  EngineConfig engine = load_engine_config(project_root());
  Policy policy(policy_config_for(engine));
  for (Skill skill : all_skills()) {
    EXPECT_EQ(s->skill_available(skill), policy.skill_available(skill)) << skill_name(skill);
    const std::optional<std::array<double, 2>> range = s->skill_height_range(skill);
    EXPECT_EQ(range.has_value(), policy.skill_available(skill)) << skill_name(skill);
    EXPECT_EQ(range.value_or(std::array<double, 2>{0, 0}), policy.height_range(skill)) << skill_name(skill);
  }
  EXPECT_TRUE(s->skill_available(Skill::Jump));      // the running jump is in every policy since Policy II
  EXPECT_TRUE(s->skill_available(Skill::Backflip));  // configs/skills/backflip.json ships
  EXPECT_NO_THROW(s->request_skill(Skill::Backflip, std::nullopt));

  auto without_sideflip = make_session({}, {Skill::Sideflip});
  EXPECT_TRUE(without_sideflip->skill_available(Skill::Backflip));
  EXPECT_FALSE(without_sideflip->skill_available(Skill::Sideflip));
  EXPECT_EQ(without_sideflip->skill_height_range(Skill::Sideflip), std::nullopt);
}

TEST(Session, APolicySwitchStartsANewEpisodeWithThatPolicysSkills) {
  auto s = make_session();
  const EngineConfig engine = load_engine_config(project_root());
  PolicyConfig learned = policy_config_for(engine);
  learned.learned_walk = load_learned_walk(project_root() / "assets/weights/policy-rl-walk.safetensors");
  s->add_policy("rl-walk", learned);
  EXPECT_EQ(s->policy_names(), (std::vector<std::string>{"model", "rl-walk"}));
  EXPECT_THROW(s->add_policy("rl-walk", learned), std::invalid_argument);
  EXPECT_THROW(s->set_policy("bogus"), std::invalid_argument);
  s->start();
  EXPECT_THROW(s->add_policy("late", learned), std::logic_error);
  wait_sim_time(*s, 0.1);
  EXPECT_EQ(s->status().policy, "model");
  const uint64_t episode = s->status().episode;
  ASSERT_TRUE(s->wait_applied(s->set_policy("rl-walk"), 10s));
  SessionStatus st = s->status();
  EXPECT_EQ(st.policy, "rl-walk");
  EXPECT_EQ(st.episode, episode + 1);
  EXPECT_NE(st.last_notice.text.find("policy rl-walk drives"), std::string::npos) << st.last_notice.text;
  for (Skill skill : all_skills()) {
    EXPECT_FALSE(s->skill_available(skill)) << skill_name(skill);
    EXPECT_EQ(s->skill_height_range(skill), std::nullopt) << skill_name(skill);
    EXPECT_THROW(s->request_skill(skill, std::nullopt), Unavailable);
  }
  wait_sim_time(*s, 2.0);  // stood up by the model's StandUp, then the learned policy walks
  EXPECT_EQ(s->status().state, "locomotion");
  ASSERT_TRUE(s->wait_applied(s->set_policy("model"), 10s));
  EXPECT_EQ(s->status().policy, "model");
  EXPECT_TRUE(s->skill_available(Skill::Backflip));
}

TEST(Session, ASkillThePolicyRefusesIsReportedWithItsReason) {
  // Still standing up: the policy takes skills only from locomotion, and the session says why. The
  // clock never moves, so the sim stays at the start of the stand-up whatever the machine's load.
  SessionOptions options;
  options.clock = std::make_shared<test::ManualClock>();
  auto s = make_session(options);
  s->start();
  EXPECT_EQ(s->status().notices, 0);
  ASSERT_TRUE(s->wait_applied(s->request_skill(Skill::Jump, 0.5), 10s));
  const SessionStatus st = s->status();
  EXPECT_DOUBLE_EQ(st.command.jump_height, Command{}.jump_height) << "a refused request leaves cmd[3] as it was";
  EXPECT_EQ(st.notices, 1);
  EXPECT_NE(st.last_notice.text.find("jump refused: "), std::string::npos) << st.last_notice.text;
  EXPECT_GE(st.last_notice.time, 0.0);
  EXPECT_EQ(s->scenario()["events"][0]["skill"], "jump") << "the refused request is in the log: a replay refuses it too";
}

TEST(Session, WhatBecameOfASkillIsTheNotice) {
  Paced p;
  p.run_for(1.5, 1.0);  // stand up
  ASSERT_TRUE(p.session->wait_applied(p.session->set_command(0.5, 0, 0), 10s));
  p.run_for(1.5, 1.0);
  const int before = p.session->status().notices;
  ASSERT_TRUE(p.session->wait_applied(p.session->request_skill(Skill::Jump, 0.35), 10s));
  p.run_for(2.0, 1.0);
  const SessionStatus st = p.session->status();
  EXPECT_EQ(st.notices, before + 1);
  EXPECT_EQ(st.last_notice.text.rfind("jump landed; turning back ", 0), 0u) << st.last_notice.text;
  EXPECT_GT(st.last_notice.time, 3.0);
}

TEST(Session, VelocityPushChangesTheTrunkVelocity) {
  auto s = make_session();
  s->start();
  wait_sim_time(*s, 1.5);  // standing by now
  ASSERT_TRUE(s->wait_applied(s->pause(), 10s));
  double before = s->samples_after(0).back().truth.vy;
  PushRequest p;
  p.kind = PushKind::VelocityChange;
  p.magnitude = 1.0;
  p.direction = *named_push_direction("left");
  p.duration = 0.05;
  ASSERT_TRUE(s->wait_applied(s->push(p), 10s));
  ASSERT_TRUE(s->wait_applied(s->step(30), 10s));
  double peak = 0;
  for (const auto& row : s->samples_after(0)) peak = std::max(peak, row.truth.vy - before);
  EXPECT_GT(peak, 0.4) << "a 1 m/s push to the left gave only " << peak << " m/s";
}

TEST(Session, PushValuesAreChecked) {
  auto s = make_session();
  PushRequest p;
  p.magnitude = 10;  // m/s: too much
  EXPECT_THROW(s->push(p), std::invalid_argument);
  p.magnitude = 1;
  p.direction = {0, 0, 0};
  EXPECT_THROW(s->push(p), std::invalid_argument);
  p.direction = {1, 0, 0};
  p.duration = 0;
  EXPECT_THROW(s->push(p), std::invalid_argument);
  p.duration = 0.1;
  p.kind = PushKind::Force;
  p.magnitude = 1e6;
  EXPECT_THROW(s->push(p), std::invalid_argument);
}

TEST(Session, ScenarioExportRecordsSeedAndTimedEventsAndReplays) {
  auto s = make_session();
  s->start();
  ASSERT_TRUE(s->wait_applied(s->reset(9), 10s));
  s->set_command(0.4, 0, 0);
  ASSERT_TRUE(s->wait_applied(s->set_estimator("none"), 10s));
  nlohmann::json sc = s->scenario();
  EXPECT_EQ(sc["seed"], 9);
  ASSERT_EQ(sc["events"].size(), 2u);
  EXPECT_EQ(sc["events"][0]["type"], "command");
  EXPECT_EQ(sc["events"][0]["vx"], 0.4);
  EXPECT_EQ(sc["events"][1]["type"], "estimator");
  EXPECT_EQ(sc["events"][1]["name"], "none");

  EXPECT_EQ(sc["initial"]["state"], "stand_up") << "the state the session started from";
  EXPECT_EQ(sc["estimator"], "truth") << "the driver at the episode's start";

  nlohmann::json replay = {{"seed", 3},
                           {"duration", 1},
                           {"estimator", "truth"},
                           {"events",
                            {{{"t", 0.0}, {"type", "push"}, {"dv", 0.2}, {"direction", "back"}},
                             {{"t", 0.1}, {"type", "command"}, {"vx", 0.3}}}}};
  ASSERT_TRUE(s->wait_applied(s->load_scenario(replay), 10s));
  EXPECT_EQ(s->status().seed, 3u);
  EXPECT_EQ(s->status().driver, "truth");
  wait_sim_time(*s, 0.15);
  EXPECT_DOUBLE_EQ(s->status().command.vx, 0.3);
  auto events = s->scenario()["events"];
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0]["type"], "push");  // played in time order
  EXPECT_EQ(events[1]["type"], "command");
}

TEST(Session, BadScenariosAreRefusedNamingTheKey) {
  auto s = make_session();
  auto message = [&](const nlohmann::json& j) {
    try {
      s->load_scenario(j);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message({{"duration", 1}, {"events", nlohmann::json::array()}}).find("seed"), std::string::npos);
  EXPECT_NE(message({{"seed", 1}, {"events", nlohmann::json::array()}}).find("duration"), std::string::npos);
  EXPECT_NE(message({{"seed", 1}, {"duration", 1}, {"bogus", 2}}).find("bogus"), std::string::npos);
  EXPECT_NE(message({{"seed", 1}, {"duration", 1}, {"events", {{{"t", 1}, {"type", "command"}, {"vx", 9}}}}})
                .find("events[0].vx"),
            std::string::npos);
  EXPECT_NE(message({{"seed", 1}, {"duration", 1}, {"events", {{{"type", "command"}}}}}).find("events[0].t"),
            std::string::npos);
  EXPECT_NE(message({{"seed", 1}, {"duration", 1}, {"events", {{{"t", 1}, {"type", "estimator"}, {"name", "bogus"}}}}})
                .find("bogus"),
            std::string::npos);
}

TEST(Session, ScenarioSkillEventsAreCheckedAgainstThePolicysSkills) {
  auto s = make_session({}, {Skill::Sideflip});
  const nlohmann::json backflip = {
      {"seed", 1}, {"duration", 2}, {"events", {{{"t", 1}, {"type", "jump"}, {"skill", "backflip"}}}}};
  const nlohmann::json sideflip = {
      {"seed", 1}, {"duration", 2}, {"events", {{{"t", 1}, {"type", "jump"}, {"skill", "sideflip"}}}}};
  EXPECT_NO_THROW(s->load_scenario(backflip));  // the shipped backflip
  try {
    s->load_scenario(sideflip);
    ADD_FAILURE() << "a sideflip event was accepted by a policy without the sideflip";
  } catch (const Unavailable& e) {
    EXPECT_NE(std::string(e.what()).find("sideflip"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("available"), std::string::npos) << e.what();
  }
}

// Many threads throw good, odd and bad requests at once; the sim thread keeps stepping.
TEST(Session, BurstOfBadAndOddRequestsNeverStopsTheSim) {
  auto s = make_session();
  s->start();
  std::vector<std::thread> clients;
  std::atomic<int> refused{0};
  for (int c = 0; c < 4; ++c) {
    clients.emplace_back([&, c] {
      for (int i = 0; i < 300; ++i) {
        try {
          switch ((i + c) % 12) {
            case 0:
              s->set_command(NAN, 0, 0);
              break;
            case 1:
              s->set_command(1e9, -1e9, 0);
              break;
            case 2:
              s->set_command(0.3 * (i % 3), 0.1, -0.5);
              break;
            case 3:
              s->set_speed(i % 2 ? 2.0 : 0.1);
              break;
            case 4:
              s->step(i % 2 ? 0 : 3);
              break;
            case 5:
              s->resume();
              break;
            case 6:
              s->set_estimator(i % 2 ? "none" : "nope");
              break;
            case 7:
              s->reset(static_cast<uint64_t>(i));
              break;
            case 8:
              s->push({PushKind::Force, 50.0 * (i % 5), {0, 1, 0}, 0.05});
              break;
            case 9:
              s->push({PushKind::VelocityChange, 1.0, {NAN, 0, 0}, 0.1});
              break;
            case 10:
              s->request_skill(Skill::Sideflip, 0.4);
              break;
            case 11:
              s->set_estimator("truth");
              break;
          }
        } catch (const std::exception&) {
          ++refused;
        }
      }
    });
  }
  for (auto& t : clients) t.join();
  EXPECT_GT(refused.load(), 0);
  ASSERT_TRUE(s->wait_applied(s->set_speed(1.0), 30s));
  ASSERT_TRUE(s->wait_applied(s->resume(), 30s));
  double t0 = s->status().time;
  wait_sim_time(*s, s->status().scenario_time + 0.1);
  EXPECT_GT(s->status().time, t0);
  EXPECT_TRUE(s->running());
}

TEST(Session, StopJoinsPromptlyAndWakesWaiters) {
  auto s = make_session();
  s->start();
  std::atomic<bool> woke{false};
  std::thread waiter([&] {
    s->wait_samples(UINT64_MAX - 1, 60s);
    woke = true;
  });
  s->stop();  // whether the waiter blocked before or after, it returns: stop sets what it waits for
  waiter.join();
  EXPECT_TRUE(woke.load());
  EXPECT_FALSE(s->running());
  EXPECT_EQ(s->wait_samples(UINT64_MAX - 1, 60s), s->status().last_sample) << "a wait after stop returns at once";
}

}  // namespace
}  // namespace set::session
