// Time travel over HTTP: POST /api/review pauses and moves the cursor (the live video then shows
// the reviewed tick), GET /api/review and /api/timeline answer the stored state and the markers,
// POST /api/fork replays to a tick and goes live in the recorded state, and bad times and
// estimators get a 400 naming the field.
#include "tests/web/live_server.h"

namespace set::web::test {
namespace {

using nlohmann::json;

TEST(ReviewRoute, PausesShowsTheStoredTickAndMovesTickByTick) {
  Live live;
  live.wait_state();
  ASSERT_TRUE(live.wait_scenario_time(1.5));
  ASSERT_EQ(live.post("/api/jump", R"({"type": "jump"})").status, 200);
  ASSERT_TRUE(live.wait_scenario_time(2.0));

  Answer a = live.post("/api/review", "{}");
  ASSERT_EQ(a.status, 200) << a.body.dump();
  ASSERT_TRUE(a.body["reviewing"].get<bool>());
  const double to = a.body["to"], from = a.body["from"];
  EXPECT_EQ(a.body["cursor"]["t"].get<double>(), to) << "entering review shows the newest tick";
  EXPECT_TRUE(live.session->status().paused);
  EXPECT_GT(to - from, 1.9);

  a = live.post("/api/review", R"({"t": 1.0})");
  ASSERT_EQ(a.status, 200) << a.body.dump();
  const json cursor = a.body["cursor"];
  EXPECT_NEAR(cursor["t"].get<double>(), 1.0, 0.0101);
  EXPECT_EQ(cursor["estimates"].size(), live.session->estimator_names().size());
  EXPECT_EQ(cursor["qpos"].size(), static_cast<size_t>(live.session->model()->nq));
  EXPECT_GT(cursor["truth"]["h"].get<double>(), 0.05);
  EXPECT_EQ(live.get_json("/api/review")["cursor"], cursor);
  json state = live.get_json("/api/state");
  EXPECT_TRUE(state["review"]["active"].get<bool>());
  EXPECT_EQ(state["review"]["t"], cursor["t"]);
  // The live video shows the reviewed tick (its frame's sim time is the tick's).
  EXPECT_TRUE(live.wait_for(
      [&] {
        auto f = live.video->frames().latest();
        return f && f->sim_time == cursor["t"].get<double>();
      },
      30s));

  a = live.post("/api/review", R"({"step": 5})");
  EXPECT_NEAR(a.body["cursor"]["t"].get<double>() - cursor["t"].get<double>(), 0.1, 1e-9);
  a = live.post("/api/review", R"({"t": 0, "step": -3})");
  EXPECT_EQ(a.body["cursor"]["t"].get<double>(), from) << "stepping past the oldest tick stops there";

  auto c = live.client();
  auto jpeg = c.Get("/api/review/frame.jpg");
  ASSERT_TRUE(jpeg);
  EXPECT_EQ(jpeg->status, 200);
  EXPECT_EQ(jpeg->get_header_value("Content-Type"), "image/jpeg");
  EXPECT_GT(jpeg->body.size(), 1000u);
  EXPECT_EQ(std::stod(jpeg->get_header_value("X-Sim-Time")), from);

  json timeline = live.get_json("/api/timeline");
  bool jump_marked = false;
  for (const auto& m : timeline["markers"])
    for (const auto& k : m["kinds"]) jump_marked = jump_marked || (k == "skill" && m["t"].get<double>() > 1.4);
  EXPECT_TRUE(jump_marked) << timeline.dump();

  ASSERT_EQ(live.post("/api/sim", R"({"action": "resume"})").status, 200);
  EXPECT_FALSE(live.get_json("/api/review")["reviewing"].get<bool>());
  EXPECT_TRUE(live.session->running());
}

TEST(ReviewRoute, BadTimesAndStepsGet400NamingTheField) {
  Live live;
  live.wait_state();
  ASSERT_TRUE(live.wait_scenario_time(0.5));
  for (const char* body : {R"({"t": -1})", R"({"t": 1e6})", R"({"t": "soon"})", R"({"t": null})", R"({"t": 1e400})"}) {
    Answer a = live.post("/api/review", body);
    EXPECT_EQ(a.status, 400) << body << " -> " << a.body.dump();
    if (a.body.contains("field")) {
      EXPECT_EQ(a.body["field"], "t") << body;
    }
  }
  EXPECT_EQ(live.post("/api/review", R"({"step": 0.5})").body["field"], "step");
  EXPECT_EQ(live.post("/api/review", R"({"when": 1})").body["field"], "when");
  EXPECT_EQ(live.post("/api/fork", R"({"t": -1})").body["field"], "t");
  EXPECT_EQ(live.post("/api/fork", R"({"t": 0.3, "estimator": "nope"})").body["field"], "estimator");
  EXPECT_EQ(live.post("/api/fork", R"({"t": 0.3, "estimator": "set"})").status, 409);  // known, not loaded
  EXPECT_EQ(live.post("/api/fork", "{}").body["field"], "t");  // not reviewing: no cursor to fork from
  auto c = live.client();
  auto jpeg = c.Get("/api/review/frame.jpg?t=abc");
  ASSERT_TRUE(jpeg);
  EXPECT_EQ(jpeg->status, 400);
  EXPECT_EQ(c.Get("/api/review/frame.jpg?t=99999")->status, 400);
  EXPECT_TRUE(live.session->running());
}

TEST(ForkRoute, GoesLiveFromTheTickInTheRecordedState) {
  Live live;
  live.wait_state();
  ASSERT_TRUE(live.wait_scenario_time(0.8));
  ASSERT_EQ(live.post("/api/command", R"({"vx": 0.4})").status, 200);
  ASSERT_EQ(live.post("/api/push", R"({"dv": 0.4, "direction": "left"})").status, 200);
  ASSERT_TRUE(live.wait_scenario_time(2.5));
  const json before = live.post("/api/review", R"({"t": 2.0})").body["cursor"];
  const uint64_t episode = live.session->status().episode;

  Answer a = live.post("/api/fork", R"({"estimator": "none"})");  // from the cursor
  ASSERT_EQ(a.status, 200) << a.body.dump();
  EXPECT_EQ(a.body["until"], before["t"]);
  json fork;
  ASSERT_TRUE(
      live.wait_for([&] { return (fork = live.get_json("/api/state")["fork"]).value("finished", false); }, 60s));
  EXPECT_TRUE(fork["identical"].get<bool>()) << fork.dump();
  EXPECT_EQ(fork["driver"], "none");
  EXPECT_GT(fork["replay_rate"].get<double>(), 0.0);
  EXPECT_GT(live.session->status().episode, episode);
  EXPECT_FALSE(live.session->status().paused);

  const json after = live.post("/api/review", "{\"t\": " + before["t"].dump() + "}").body["cursor"];
  EXPECT_EQ(after["t"], before["t"]);
  EXPECT_EQ(after["truth"], before["truth"]) << "bit for bit, through JSON's round-trip doubles";
  EXPECT_EQ(after["qpos"], before["qpos"]);
  EXPECT_EQ(after["estimates"], before["estimates"]);
}

}  // namespace
}  // namespace set::web::test
