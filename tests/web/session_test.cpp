// The live session: requests apply at tick boundaries, pause/step/speed pace the sim, telemetry
// rows come out at the estimator rate, and no burst of bad requests stops the sim thread.
#include "engine/session/session.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "common/paths.h"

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

// The skill support serve gives its session: every skill the policy has.
SessionOptions policy_skills() {
  SessionOptions options;
  options.skills.from_policy = true;
  options.skills.request = [](Episode& episode, Skill skill, double) { episode.request_skill(skill); };
  return options;
}

// Waits (generously) until the sim has reached sim time t.
void wait_sim_time(const Session& s, double t) {
  auto give_up = std::chrono::steady_clock::now() + 30s;
  while (s.status().scenario_time < t && std::chrono::steady_clock::now() < give_up) std::this_thread::sleep_for(5ms);
  ASSERT_GE(s.status().scenario_time, t) << "the sim did not reach t = " << t;
}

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
  auto s = make_session();
  s->start();
  wait_sim_time(*s, 0.05);
  ASSERT_TRUE(s->wait_applied(s->pause(), 10s));
  double t0 = s->status().time;
  EXPECT_TRUE(s->status().paused);
  std::this_thread::sleep_for(150ms);
  EXPECT_EQ(s->status().time, t0);
  ASSERT_TRUE(s->wait_applied(s->resume(), 10s));
  wait_sim_time(*s, s->status().scenario_time + 0.05);
  EXPECT_GT(s->status().time, t0);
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

TEST(Session, StepWhileRunningPausesFirst) {
  auto s = make_session();
  s->start();
  wait_sim_time(*s, 0.02);
  ASSERT_TRUE(s->wait_applied(s->step(1), 10s));
  EXPECT_TRUE(s->status().paused);
  double t = s->status().time;
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(s->status().time, t);
}

// Pacing never runs ahead of speed × wall time; a slow speed is kept to.
TEST(Session, SpeedFactorPacesSimTimeAgainstWallTime) {
  auto s = make_session();
  s->start();
  for (double speed : {0.2, 1.0}) {
    ASSERT_TRUE(s->wait_applied(s->set_speed(speed), 10s));
    double t0 = s->status().time;
    auto w0 = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(600ms);
    double sim = s->status().time - t0;
    double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    EXPECT_LE(sim, speed * wall + 0.02) << "speed " << speed << " ran ahead";
    if (speed <= 0.2) {
      EXPECT_GE(sim, 0.5 * speed * wall) << "speed " << speed << " fell far behind";
    }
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

TEST(Session, SkillsAnswerNotAvailableWithoutASkillHook) {
  auto s = make_session();
  for (Skill skill : {Skill::Jump, Skill::Backflip, Skill::Sideflip}) {
    EXPECT_FALSE(s->skill_available(skill)) << skill_name(skill);
    EXPECT_THROW(s->request_skill(skill, std::nullopt), Unavailable) << skill_name(skill);
  }
  EXPECT_THROW(s->request_skill(Skill::Jump, 5.0), std::invalid_argument);  // range checked first
}

TEST(Session, SkillsThePolicyLacksAnswerNotAvailableNamingTheSkill) {
  auto s = make_session(policy_skills(), {Skill::Backflip, Skill::Sideflip});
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
  SessionOptions options = policy_skills();
  options.skills.available = {Skill::Backflip, Skill::Sideflip};  // replaced by what the policy says
  auto s = make_session(options);
  EngineConfig engine = load_engine_config(project_root());
  Policy policy(policy_config_for(engine));
  for (Skill skill : {Skill::Jump, Skill::Backflip, Skill::Sideflip})
    EXPECT_EQ(s->skill_available(skill), policy.skill_available(skill)) << skill_name(skill);
  EXPECT_TRUE(s->skill_available(Skill::Jump));      // the running jump is in every policy since Policy II
  EXPECT_TRUE(s->skill_available(Skill::Backflip));  // configs/skills/backflip.json ships
  EXPECT_NO_THROW(s->request_skill(Skill::Backflip, std::nullopt));

  options.skills.available = {Skill::Backflip, Skill::Sideflip};
  auto without_sideflip = make_session(options, {Skill::Sideflip});
  EXPECT_TRUE(without_sideflip->skill_available(Skill::Backflip));
  EXPECT_FALSE(without_sideflip->skill_available(Skill::Sideflip));
}

TEST(Session, SkillRequestsReachThePolicyHookWhenOneIsGiven) {
  SessionOptions options;
  std::atomic<int> calls{0};
  std::atomic<double> height{0};
  options.skills.available = {Skill::Jump};
  options.skills.request = [&](Episode&, Skill skill, double h) {
    EXPECT_EQ(skill, Skill::Jump);
    height = h;
    ++calls;
  };
  auto s = make_session(std::move(options));
  s->start();
  ASSERT_TRUE(s->wait_applied(s->request_skill(Skill::Jump, 0.5), 10s));
  EXPECT_EQ(calls.load(), 1);
  EXPECT_DOUBLE_EQ(height.load(), 0.5);
  EXPECT_DOUBLE_EQ(s->status().command.jump_height, 0.5);
  EXPECT_THROW(s->request_skill(Skill::Sideflip, std::nullopt), Unavailable);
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

  nlohmann::json replay = {{"seed", 3},
                           {"estimator", "truth"},
                           {"events",
                            {{{"t", 0.1}, {"type", "command"}, {"vx", 0.3}},
                             {{"t", 0.0}, {"type", "push"}, {"dv", 0.2}, {"direction", "back"}}}}};
  ASSERT_TRUE(s->wait_applied(s->load_scenario(replay), 10s));
  EXPECT_EQ(s->status().seed, 3u);
  EXPECT_EQ(s->status().driver, "truth");
  wait_sim_time(*s, 0.15);
  EXPECT_DOUBLE_EQ(s->status().command.vx, 0.3);
  auto events = s->scenario()["events"];
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0]["type"], "push");  // played in time order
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
  EXPECT_NE(message({{"events", nlohmann::json::array()}}).find("seed"), std::string::npos);
  EXPECT_NE(message({{"seed", 1}, {"bogus", 2}}).find("bogus"), std::string::npos);
  EXPECT_NE(message({{"seed", 1}, {"events", {{{"t", 1}, {"type", "command"}, {"vx", 9}}}}}).find("events[0].vx"),
            std::string::npos);
  EXPECT_NE(message({{"seed", 1}, {"events", {{{"type", "command"}}}}}).find("events[0].t"), std::string::npos);
  EXPECT_NE(message({{"seed", 1}, {"events", {{{"t", 1}, {"type", "jump"}, {"skill", "backflip"}}}}}).find("available"),
            std::string::npos);  // this session has no skill hook: no skill at all
}

TEST(Session, ScenarioSkillEventsAreCheckedAgainstThePolicysSkills) {
  auto s = make_session(policy_skills(), {Skill::Sideflip});
  const nlohmann::json backflip = {{"seed", 1}, {"events", {{{"t", 1}, {"type", "jump"}, {"skill", "backflip"}}}}};
  const nlohmann::json sideflip = {{"seed", 1}, {"events", {{{"t", 1}, {"type", "jump"}, {"skill", "sideflip"}}}}};
  EXPECT_NO_THROW(s->load_scenario(backflip));  // the shipped backflip
  try {
    s->load_scenario(sideflip);
    ADD_FAILURE() << "a sideflip event was accepted by a policy without the sideflip";
  } catch (const std::invalid_argument& e) {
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
  std::thread waiter([&] { s->wait_samples(UINT64_MAX - 1, 60s); });
  std::this_thread::sleep_for(50ms);
  auto t0 = std::chrono::steady_clock::now();
  s->stop();
  waiter.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);  // a hang guard, not a target
  EXPECT_FALSE(s->running());
}

}  // namespace
}  // namespace set::session
