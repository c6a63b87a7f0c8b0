// The web server against a live session on an ephemeral loopback port: every route's happy path
// and bad input, the SSE and MJPEG streams, the viewer cap, and a prompt stop.
#include <atomic>

#include "engine/policy/skill_table.h"
#include "tests/web/live_server.h"

namespace set::web {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using nlohmann::json;
using test::Live;

// One server for the tests that do not stop or starve it.
class ServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    live_ = new Live();
    live_->wait_state();
  }
  static void TearDownTestSuite() {
    delete live_;
    live_ = nullptr;
  }
  httplib::Result post(const std::string& path, const std::string& body) {
    auto c = live_->client();
    return c.Post(path.c_str(), body, "application/json");
  }
  json post_ok(const std::string& path, const json& body) {
    auto r = post(path, body.dump());
    EXPECT_TRUE(r) << path;
    if (!r) return {};
    EXPECT_EQ(r->status, 200) << path << " " << body.dump() << " -> " << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
    return json::parse(r->body);
  }
  // A 4xx with a JSON body {"error": ...}; returns the body.
  json post_refused(const std::string& path, const std::string& body, int status) {
    auto r = post(path, body);
    EXPECT_TRUE(r) << path;
    if (!r) return {};
    EXPECT_EQ(r->status, status) << path << " " << body << " -> " << r->body;
    json j = json::parse(r->body, nullptr, false);
    EXPECT_TRUE(j.is_object() && j.contains("error")) << r->body;
    return j;
  }
  json state() {
    auto c = live_->client();
    auto r = c.Get("/api/state");
    EXPECT_TRUE(r && r->status == 200);
    return r ? json::parse(r->body) : json{};
  }
  static Live* live_;
};
Live* ServerTest::live_ = nullptr;

TEST(ServerStart, StateAnswers503WithRetryAfterUntilTheFirstFrameExists) {
  Live live(/*start_video=*/false);
  auto c = live.client();
  auto r = c.Get("/api/state");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503);
  EXPECT_TRUE(r->has_header("Retry-After"));
  EXPECT_TRUE(json::parse(r->body).contains("error"));
  live.video->start();
  json s = live.wait_state();
  EXPECT_GE(s["video"]["frame_seq"].get<int>(), 1);
}

TEST(ServerStart, RefusesAPortThatAlreadyAnswers) {
  Live live;
  EXPECT_TRUE(port_answers("127.0.0.1", live.port));
  ServerOptions so;
  so.port = live.port;
  Server second(*live.session, nullptr, so);
  EXPECT_THROW(second.bind(), std::runtime_error);
}

TEST_F(ServerTest, StateDescribesTheSession) {
  json s = state();
  EXPECT_EQ(s["estimators"], json({"truth", "none"}));
  EXPECT_EQ(s["missing_estimators"], json({"set"}));
  EXPECT_EQ(s["skills"]["jump"], true);  // every skill the policy has (ServerSkills below takes one away)
  EXPECT_EQ(s["notices"], 0);
  EXPECT_TRUE(s["notice"].contains("text"));
  EXPECT_TRUE(s["cameras"].size() >= 4u);
  EXPECT_TRUE(s["video"]["available"].get<bool>());
  EXPECT_TRUE(s.contains("real_time_factor"));
  EXPECT_TRUE(s.contains("state"));
}

TEST_F(ServerTest, CommandAppliesAndKeepsFieldsLeftOut) {
  json r = post_ok("/api/command", {{"vx", 0.3}, {"vy", 0.1}, {"yaw_rate", -0.2}});
  EXPECT_TRUE(r["applied"].get<bool>());
  post_ok("/api/command", {{"vx", 0.0}});
  json s = state();
  EXPECT_DOUBLE_EQ(s["command"]["vx"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(s["command"]["vy"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(s["command"]["yaw_rate"].get<double>(), -0.2);
  post_ok("/api/command", {{"vx", 0.0}, {"vy", 0.0}, {"yaw_rate", 0.0}});
}

TEST_F(ServerTest, BadCommandsGet400NamingTheField) {
  EXPECT_EQ(post_refused("/api/command", R"({"vx": 9})", 400)["field"], "vx");
  EXPECT_EQ(post_refused("/api/command", R"({"vy": "fast"})", 400)["field"], "vy");
  EXPECT_EQ(post_refused("/api/command", R"({"vx": 0.1, "warp": 1})", 400)["field"], "warp");
  post_refused("/api/command", R"({"vx": 0.1)", 400);                                             // malformed
  post_refused("/api/command", R"([1, 2, 3])", 400);                                              // not an object
  post_refused("/api/command", "", 400);                                                          // nothing to set
  EXPECT_EQ(post_refused("/api/command", R"({"yaw_rate": 1e999})", 400).value("field", ""), "");  // not JSON
}

TEST_F(ServerTest, JumpIsCheckedNamingTheField) {
  EXPECT_EQ(post_refused("/api/jump", R"({"type": "moonwalk"})", 400)["field"], "type");
  EXPECT_EQ(post_refused("/api/jump", R"({"type": "jump", "height": 7})", 400)["field"], "height");
  EXPECT_EQ(post_refused("/api/jump", R"({})", 400)["field"], "type");
}

// Every skill the policy has, here a policy without the sideflip (whichever flip configs ship).
TEST(ServerSkills, JumpAnswers409ForASkillThePolicyLacksAndTakesTheOthers) {
  Live live(true, 16, {}, [](session::SessionOptions&, PolicyConfig& policy) { policy.sideflip.reset(); });
  json s = live.wait_state();
  EXPECT_EQ(s["skills"]["jump"], true);
  EXPECT_EQ(s["skills"]["backflip"], true);  // configs/skills/backflip.json ships
  EXPECT_EQ(s["skills"]["sideflip"], false);
  // The dashboard's buttons: every skill of the table, in its order, with its label and key.
  ASSERT_EQ(s["skill_table"].size(), skill_names().size());
  for (size_t i = 0; i < skill_names().size(); ++i) {
    const json& e = s["skill_table"][i];
    EXPECT_EQ(e["name"], skill_names()[i]);
    EXPECT_EQ(e["label"], skill_entry(Skill(static_cast<int>(i))).label);
    EXPECT_EQ(e["key"], skill_entry(Skill(static_cast<int>(i))).key);
    EXPECT_EQ(e["available"], s["skills"][skill_names()[i]]) << skill_names()[i];
  }
  EXPECT_EQ(s["skill_table"][2]["name"], "sideflip");
  EXPECT_EQ(s["skill_table"][2]["available"], false);
  EXPECT_TRUE(s["skill_table"][2]["height_range"].is_null());
  const PolicyConfig shipped = load_policy_config(project_root());
  EXPECT_EQ(s["skill_table"][1]["height_range"], json(shipped.backflip->height_range));
  EXPECT_EQ(s["skill_table"][0]["height_range"], json(shipped.jump.height_range));
  auto c = live.client();
  auto r = c.Post("/api/jump", R"({"type": "sideflip"})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 409) << r->body;
  json j = json::parse(r->body, nullptr, false);
  EXPECT_NE(j.value("error", "").find("not available"), std::string::npos) << r->body;
  EXPECT_EQ(j.value("skill", ""), "sideflip");
  r = c.Post("/api/jump", R"({"type": "backflip"})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body, nullptr, false).value("skill", ""), "backflip");
}

TEST_F(ServerTest, PushTakesVelocityChangeOrForceWithADirection) {
  post_ok("/api/push", {{"dv", 0.3}, {"direction", "left"}, {"duration", 0.05}});
  post_ok("/api/push", {{"force", 20}, {"direction", {1, 0, 0}}, {"duration", 0.1}});
  post_ok("/api/push", {{"dv", 0.2}});  // default direction front, default duration
  EXPECT_EQ(post_refused("/api/push", R"({"dv": 0.2, "force": 10})", 400)["field"], "dv");
  EXPECT_EQ(post_refused("/api/push", R"({"dv": 50})", 400)["field"], "dv");
  EXPECT_EQ(post_refused("/api/push", R"({"dv": 0.5, "direction": "sideways"})", 400)["field"], "direction");
  EXPECT_EQ(post_refused("/api/push", R"({"dv": 0.5, "direction": [0, 0, 0]})", 400)["field"], "direction");
  EXPECT_EQ(post_refused("/api/push", R"({"dv": 0.5, "direction": [1, 0]})", 400)["field"], "direction");
  EXPECT_EQ(post_refused("/api/push", R"({"dv": 0.5, "duration": 0})", 400)["field"], "duration");
  EXPECT_EQ(post_refused("/api/push", R"({"dv": 0.5, "t": 1})", 400)["field"], "t");
}

TEST_F(ServerTest, PolicySwitchesOnlyToOneTheServerHas) {
  EXPECT_EQ(state()["policy"], "model");
  EXPECT_EQ(state()["policies"], json::array({"model"}));  // this server was given no other
  EXPECT_EQ(post_ok("/api/policy", {{"name", "model"}})["policy"], "model");
  EXPECT_EQ(post_refused("/api/policy", R"({"name": "rl-walk"})", 400)["field"], "name");
  EXPECT_EQ(post_refused("/api/policy", R"({"name": ["model"]})", 400)["field"], "name");
  EXPECT_EQ(post_refused("/api/policy", R"({})", 400)["field"], "name");
  EXPECT_EQ(post_refused("/api/policy", R"({"name": "model", "seed": 1})", 400)["field"], "seed");
  EXPECT_EQ(state()["policy"], "model");
}

TEST_F(ServerTest, EstimatorSwitchesByNameAmongLoadedOnes) {
  post_ok("/api/estimator", {{"name", "none"}});
  EXPECT_EQ(state()["driver"], "none");
  post_ok("/api/estimator", {{"name", "truth"}});
  EXPECT_EQ(state()["driver"], "truth");
  post_refused("/api/estimator", R"({"name": "set"})", 409);  // known, but no weights here
  EXPECT_EQ(post_refused("/api/estimator", R"({"name": "oracle"})", 400)["field"], "name");
  EXPECT_EQ(post_refused("/api/estimator", R"({"name": 3})", 400)["field"], "name");
}

TEST_F(ServerTest, SimPauseStepSpeedResume) {
  post_ok("/api/sim", {{"action", "pause"}});
  json a = state();
  EXPECT_TRUE(a["paused"].get<bool>());
  post_ok("/api/sim", {{"action", "step"}});
  post_ok("/api/sim", {{"action", "step"}, {"value", 10}});
  json b = state();
  EXPECT_NEAR(b["time"].get<double>() - a["time"].get<double>(), 11 * live_->session->policy_dt(), 1e-9);
  post_ok("/api/sim", {{"action", "speed"}, {"value", 0.5}});
  EXPECT_DOUBLE_EQ(state()["speed"].get<double>(), 0.5);
  post_ok("/api/sim", {{"action", "speed"}, {"value", 1}});
  post_ok("/api/sim", {{"action", "resume"}});
  EXPECT_FALSE(state()["paused"].get<bool>());
  EXPECT_EQ(post_refused("/api/sim", R"({"action": "speed", "value": 3})", 400)["field"], "value");
  EXPECT_EQ(post_refused("/api/sim", R"({"action": "speed"})", 400)["field"], "value");
  EXPECT_EQ(post_refused("/api/sim", R"({"action": "step", "value": 0.5})", 400)["field"], "value");
  EXPECT_EQ(post_refused("/api/sim", R"({"action": "rewind"})", 400)["field"], "action");
}

TEST_F(ServerTest, ResetTakesASeedAndCameraTakesAName) {
  post_ok("/api/reset", {{"seed", 5}});
  EXPECT_EQ(state()["seed"], 5);
  post_ok("/api/reset", json::object());  // the same seed again
  EXPECT_EQ(state()["seed"], 5);
  EXPECT_EQ(post_refused("/api/reset", R"({"seed": -1})", 400)["field"], "seed");
  EXPECT_EQ(post_refused("/api/reset", R"({"seed": "one"})", 400)["field"], "seed");
  post_ok("/api/camera", {{"name", "side"}});
  EXPECT_EQ(state()["video"]["camera"], "side");
  post_ok("/api/camera", {{"name", "track"}});
  EXPECT_EQ(post_refused("/api/camera", R"({"name": "drone"})", 400)["field"], "name");
}

TEST_F(ServerTest, ScenarioExportsAndLoads) {
  post_ok("/api/reset", {{"seed", 11}});
  post_ok("/api/command", {{"vx", 0.2}});
  auto c = live_->client();
  auto r = c.Get("/api/scenario");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  json sc = json::parse(r->body);
  EXPECT_EQ(sc["seed"], 11);
  ASSERT_FALSE(sc["events"].empty());
  EXPECT_EQ(sc["events"][0]["type"], "command");
  post_ok("/api/scenario", sc);
  EXPECT_EQ(state()["seed"], 11);
  EXPECT_EQ(post_refused("/api/scenario", R"({"seed": 1, "duration": 1, "events": [{"t": 0, "type": "teleport"}]})", 400)["field"],
            "events[0].type");
  post_ok("/api/command", {{"vx", 0.0}});
}

TEST_F(ServerTest, TelemetryCsvHasAHeaderRowAndARowPerSample) {
  for (uint64_t seen = 0, k = 0; k < 15; ++k) seen = live_->session->wait_samples(seen, 10s);  // a few rows
  auto c = live_->client();
  auto r = c.Get("/api/telemetry.csv");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/csv");
  std::string header = r->body.substr(0, r->body.find('\n'));
  EXPECT_EQ(header.rfind("seq,episode,t,state,driver,", 0), 0u) << header;
  EXPECT_NE(header.find("h_true"), std::string::npos);
  EXPECT_NE(header.find("h_none"), std::string::npos);
  EXPECT_NE(header.find("latency_us_truth"), std::string::npos);
  size_t lines = std::count(r->body.begin(), r->body.end(), '\n');
  EXPECT_GE(lines, 3u);
}

TEST_F(ServerTest, StateCountsAppliedRefusedAndFailedRequests) {
  json before = state()["requests"];
  post_ok("/api/command", {{"vx", 0.0}});
  post_ok("/api/command", {{"vx", 0.0}});
  post_refused("/api/command", R"({"vx": 9})", 400);
  post_refused("/api/estimator", R"({"name": "mlp:walk"})", 409);  // known, not loaded
  post_refused("/api/command", std::string(8000, ' '), 413);  // refused by the library, still counted
  json after = state()["requests"];
  auto delta = [&](const char* k) { return after[k].get<long>() - before[k].get<long>(); };
  // Other tests of this suite may not run in between; this one alone posts here.
  EXPECT_EQ(delta("applied") + delta("late"), 2);
  EXPECT_EQ(delta("refused"), 3);
  EXPECT_EQ(delta("failed"), 0);
  EXPECT_GE(after["last_id"].get<long>(), before["last_id"].get<long>() + 2);
}

TEST_F(ServerTest, ErrorsAreJsonFor404And405And413) {
  auto c = live_->client();
  auto r = c.Get("/api/nothing-here");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_TRUE(json::parse(r->body).contains("error"));
  r = c.Get("/api/command");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 405);
  EXPECT_TRUE(json::parse(r->body).contains("error"));
  std::string big = R"({"vx": 0.1, "pad": ")" + std::string(10000, 'x') + "\"}";
  r = c.Post("/api/command", big, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  EXPECT_TRUE(json::parse(r->body).contains("error")) << r->body;
  r = c.Post("/api/nothing", "{}", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_TRUE(json::parse(r->body).contains("error"));
}

// JSON bodies are parsed with their nesting bounded (common/json_text.h): no body can exhaust the
// stack of a handler, and the sim runs on.
TEST(ServerBodies, A100000DeepJsonBodyIs400AndTheServerKeepsServing) {
  Live live(true, 16, [](ServerOptions& so) { so.max_body_bytes = 1 << 20; });
  const double t0 = live.wait_state()["time"].get<double>();
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  for (const char* path : {"/api/command", "/api/scenario", "/api/push"}) {
    test::Answer a = live.post(path, deep);
    EXPECT_EQ(a.status, 400) << path;
    EXPECT_NE(a.body.value("error", "").find("nested deeper than 256 levels"), std::string::npos) << path << ": " << a.body.dump();
  }
  EXPECT_EQ(live.post("/api/command", R"({"vx": 0.2})").status, 200);
  EXPECT_TRUE(live.wait_for([&] { return live.get_json("/api/state").value("time", 0.0) > t0 + 0.2; }, 30s))
      << "the sim runs on and /api/state answers";
}

TEST_F(ServerTest, StaticFilesComeFromWebStaticOnlyWithoutTraversal) {
  auto c = live_->client();
  auto r = c.Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(r->body.find("<html"), std::string::npos);
  for (const char* bad :
       {"/../CMakeLists.txt", "/%2e%2e/CMakeLists.txt", "/..%2fCMakeLists.txt", "/vendor/uplot/../../../package.json",
        "/.git/config", "/app.js/../../web/server.cpp", "/vendor/uplot/package.json", "/index.html%00.js"}) {
    r = c.Get(bad);
    ASSERT_TRUE(r) << bad;
    EXPECT_GE(r->status, 400) << bad;
    EXPECT_LT(r->status, 500) << bad;
    EXPECT_EQ(r->body.find("cmake_minimum_required"), std::string::npos) << bad;
  }
}

// Reads a stream, handing each chunk to on_data, until on_data returns false or `seconds` pass (a
// hang guard); returns the response headers.
httplib::Headers read_stream(const Live& live, const std::string& path, double seconds,
                             const std::function<bool(const char*, size_t)>& on_data, int* status = nullptr) {
  auto c = live.client();
  httplib::Headers headers;
  auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  auto r = c.Get(
      path.c_str(),
      [&](const httplib::Response& res) {
        headers = res.headers;
        if (status) *status = res.status;
        return true;
      },
      [&](const char* data, size_t n) { return on_data(data, n) && Clock::now() < until; });
  return headers;
}

TEST_F(ServerTest, EventsAreServerSentEventsWithSamplesAtTheEstimatorRate) {
  // Messages end with a blank line; each is one "data:" line holding {"samples": [...]}. The
  // stream is read until 11 messages came (the first holds up to 2 s of backlog); 30 s: a hang guard.
  constexpr size_t kMessages = 11;
  std::string text;
  std::vector<std::string> messages;
  auto headers = read_stream(*live_, "/events", 30.0, [&](const char* d, size_t n) {
    text.append(d, n);
    for (size_t end; (end = text.find("\n\n")) != std::string::npos; text.erase(0, end + 2))
      if (text.rfind(":", 0) != 0) messages.push_back(text.substr(0, end));  // not a heartbeat comment
    return messages.size() < kMessages;
  });
  auto type = headers.find("Content-Type");
  ASSERT_NE(type, headers.end());
  EXPECT_EQ(type->second, "text/event-stream");
  EXPECT_EQ(headers.count("Content-Encoding"), 0u);
  ASSERT_EQ(messages.size(), kMessages) << "the stream stopped sending";
  // Every estimator tick of the sim is one sample, each exactly once and in order: their numbers
  // follow each other and, within an episode, their times are one estimator period (1/50 s of sim
  // time) apart, across the messages as within each.
  size_t samples = 0;
  json last;
  for (const std::string& msg : messages) {
    ASSERT_EQ(msg.rfind("data: ", 0), 0u) << msg.substr(0, 80);
    ASSERT_EQ(msg.find('\n'), std::string::npos) << "more than one line in a message";
    json j = json::parse(msg.substr(6));
    ASSERT_TRUE(j["samples"].is_array());
    EXPECT_FALSE(j["samples"].empty()) << "a message without samples";
    for (const auto& s : j["samples"]) {
      ++samples;
      EXPECT_EQ(s["truth"].size(), 4u);
      EXPECT_TRUE(s["est"].contains("truth") && s["est"].contains("none"));
      EXPECT_TRUE(s.contains("state") && s.contains("contacts") && s.contains("rtf") && s.contains("lat_us"));
      if (!last.is_null()) {
        EXPECT_EQ(s["seq"].get<uint64_t>(), last["seq"].get<uint64_t>() + 1) << "a sample missing or repeated";
        if (s["episode"] == last["episode"]) {
          EXPECT_NEAR(s["t"].get<double>() - last["t"].get<double>(), 0.02, 2e-4) << "one estimator tick apart";
        }
      }
      last = s;
    }
  }
  std::printf("[ SSE      ] %zu messages, %zu samples\n", messages.size(), samples);
}

TEST_F(ServerTest, VideoIsMjpegWithFrameSeqAndSimTimeInEachPart) {
  // Read until 5 whole parts came (a part is whole once the next boundary follows it); 30 s: a hang guard.
  constexpr int kParts = 5;
  const std::string boundary = "\r\n--setframe\r\n";
  std::string data;
  int whole = 0;
  size_t scanned = 0;
  auto headers = read_stream(*live_, "/video.mjpg", 30.0, [&](const char* d, size_t n) {
    data.append(d, n);
    for (size_t k; (k = data.find(boundary, scanned)) != std::string::npos; scanned = k + boundary.size()) ++whole;
    return whole < kParts;
  });
  ASSERT_NE(headers.find("Content-Type"), headers.end());
  EXPECT_EQ(headers.find("Content-Type")->second, "multipart/x-mixed-replace; boundary=setframe");
  ASSERT_EQ(data.rfind("--setframe\r\n", 0), 0u) << "the stream opens with a boundary";
  size_t pos = std::string("--setframe\r\n").size();
  int parts = 0;
  long last_seq = 0;
  while (true) {
    size_t head_end = data.find("\r\n\r\n", pos);
    if (head_end == std::string::npos) break;
    std::string head = data.substr(pos, head_end - pos);
    auto value = [&](const std::string& key) {
      size_t k = head.find(key + ": ");
      if (k == std::string::npos) return std::string();
      size_t e = head.find("\r\n", k);
      return head.substr(k + key.size() + 2, e == std::string::npos ? std::string::npos : e - k - key.size() - 2);
    };
    ASSERT_EQ(value("Content-Type"), "image/jpeg") << head;
    ASSERT_FALSE(value("X-Sim-Time").empty()) << head;
    long seq = std::stol(value("X-Frame-Seq"));
    size_t length = std::stoul(value("Content-Length"));
    size_t body = head_end + 4;
    if (data.size() < body + length + 14) break;  // the last part may be cut off
    EXPECT_EQ(static_cast<unsigned char>(data[body]), 0xFF);
    EXPECT_EQ(static_cast<unsigned char>(data[body + 1]), 0xD8);
    EXPECT_EQ(static_cast<unsigned char>(data[body + length - 1]), 0xD9);
    ASSERT_EQ(data.compare(body + length, 14, "\r\n--setframe\r\n"), 0) << "the boundary follows each frame at once";
    EXPECT_GE(seq, last_seq);
    last_seq = seq;
    ++parts;
    pos = body + length + 14;
  }
  std::printf("[ MJPEG    ] %d parts at 320x240\n", parts);
  EXPECT_GE(parts, kParts) << "the stream stopped sending frames";
}

TEST(ServerLimits, TheViewerPastTheCapGets503AndTheSimKeepsRunning) {
  const int cap = 16;
  Live live(true, cap);
  live.wait_state();
  test::CountLatch open, release;
  std::vector<std::thread> viewers;
  struct Release {  // the viewers are let go whatever happens below
    test::CountLatch& latch;
    std::vector<std::thread>& viewers;
    ~Release() {
      latch.add();
      for (auto& v : viewers) v.join();
    }
  } let_go{release, viewers};
  for (int i = 0; i < cap; ++i) {
    viewers.emplace_back([&] {
      read_stream(live, "/video.mjpg", 60.0, [&](const char*, size_t) {
        open.add();
        release.wait_for(1, 60s);  // holds its slot until the test is done
        return false;
      });
    });
  }
  ASSERT_TRUE(open.wait_for(cap, 30s)) << open.count() << " of " << cap << " viewers got a frame";
  auto c = live.client();
  auto r = c.Get("/video.mjpg");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503);
  EXPECT_TRUE(r->has_header("Retry-After"));
  EXPECT_NE(json::parse(r->body)["error"].get<std::string>().find("too many"), std::string::npos);
  // REST still answers while every stream slot is taken.
  auto s = c.Get("/api/state");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, 200);
  double t0 = json::parse(s->body)["time"].get<double>();
  for (int k = 0; k < 20; ++k) live.session->wait_pose(live.session->status().pose_seq, 10s);  // the sim moves on
  EXPECT_GT(json::parse(c.Get("/api/state")->body)["time"].get<double>(), t0);
}

TEST(ServerStop, StopsPromptlyWithStreamsOpen) {
  auto live = std::make_unique<Live>();
  live->wait_state();
  test::CountLatch open;
  std::vector<std::thread> clients;
  for (const char* path : {"/events", "/video.mjpg", "/events", "/video.mjpg"}) {
    clients.emplace_back([&, path] {
      bool counted = false;
      read_stream(*live, path, 60.0, [&](const char*, size_t) {
        if (!counted) counted = true, open.add();
        return true;
      });
    });
  }
  if (!open.wait_for(4, 30s)) {
    live->server->stop();  // ends the streams so that the clients can be joined
    for (auto& c : clients) c.join();
    FAIL() << open.count() << " of 4 streams opened";
  }
  auto t0 = Clock::now();
  live->server->stop();
  double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  std::printf("[ STOP     ] server stopped in %.0f ms with 4 streams open\n", ms);
  EXPECT_LT(ms, 20000);  // a hang guard (10× the 2 s target); the figure is printed above
  for (auto& c : clients) c.join();
  live.reset();
}

}  // namespace
}  // namespace set::web
