// "Save the last 20 s" over HTTP: POST /api/save_last re-renders the session's recent states into an
// MP4 off the sim thread (the sim runs on meanwhile), GET /api/state "save_last" follows it, GET
// /api/last.mp4 hands it out (H.264, yuv420p, the asked size, 25 frames per buffered second: every
// other entry of the 50 Hz history), and
// every way it can go wrong answers a JSON error.
#include "tests/live/video_support.h"
#include "tests/web/live_server.h"

namespace set::web::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using video::test::TempDir;

json save_state(const Live& live) { return live.get_json("/api/state")["save_last"]; }

Answer post(const Live& live, const std::string& body) { return live.post("/api/save_last", body); }

// /api/state's save_last once no clip is being made (generous: a loaded 2-core machine renders slowly).
json wait_saved(const Live& live) {
  json s;
  if (!live.wait_for([&] { return (s = save_state(live)).is_object() && !s.value("busy", true); }, 300s))
    ADD_FAILURE() << "the clip was never finished";
  return s;
}

TEST(SaveLastRoute, MakesAnMp4OfTheLastSecondsAtTheAskedSizeForDownload) {
  TempDir dir;
  Live live(true, 16, [&](ServerOptions& o) { o.recording_dir = dir.path / "clips"; });
  live.wait_state();
  const Answer none = live.get("/api/last.mp4");  // nothing made yet
  EXPECT_EQ(none.status, 404);
  EXPECT_TRUE(none.body.contains("error"));
  json idle = save_state(live);
  EXPECT_TRUE(idle["available"].get<bool>());
  EXPECT_FALSE(idle["busy"].get<bool>());
  EXPECT_DOUBLE_EQ(idle["max_seconds"].get<double>(), 60.0);
  EXPECT_DOUBLE_EQ(idle["default_seconds"].get<double>(), 20.0);
  EXPECT_EQ(idle["fps"].get<int>(), 25);

  ASSERT_TRUE(live.wait_scenario_time(1.5));
  Answer a = post(live, R"({"seconds": 1, "width": 160, "height": 120, "camera": "side"})");
  ASSERT_EQ(a.status, 202) << a.body.dump();
  EXPECT_EQ(a.body["frames"].get<long>(), 25);  // 1 s of the 1.5 s buffered, at 25 fps
  EXPECT_DOUBLE_EQ(a.body["duration"].get<double>(), 1.0);
  EXPECT_NEAR(a.body["to"].get<double>() - a.body["from"].get<double>(), 24.0 / 25, 1e-6);
  json done = wait_saved(live);
  ASSERT_TRUE(done.contains("last")) << done.dump();
  EXPECT_FALSE(done.contains("error")) << done.dump();
  json last = done["last"];
  EXPECT_EQ(last["number"], a.body["number"]);
  EXPECT_EQ(last["frames"].get<long>(), 25);
  EXPECT_EQ(last["width"], 160);
  EXPECT_EQ(last["camera"], "side");
  json p = probe_download(live, last["url"], dir.path / "one.mp4", last["bytes"].get<size_t>());
  expect_playable_mp4(p, dir.path / "one.mp4", 160, 120, 25);

  // More than is buffered: all of it, 25 frames per second of sim time since the session began.
  const double t_before = live.session->status().scenario_time;
  Answer all = post(live, R"({"seconds": 20, "width": 320, "height": 240})");
  const double t_after = live.session->status().scenario_time;
  ASSERT_EQ(all.status, 202) << all.body.dump();
  const long frames = all.body["frames"].get<long>();
  EXPECT_GE(frames, std::lround(25 * std::min(20.0, t_before)) - 1);
  EXPECT_LE(frames, std::lround(25 * std::min(20.0, t_after)) + 1);
  EXPECT_EQ(all.body["number"].get<int>(), a.body["number"].get<int>() + 1);
  done = wait_saved(live);
  ASSERT_TRUE(done.contains("last")) << done.dump();
  EXPECT_EQ(done["last"]["number"], all.body["number"]);
  p = probe_download(live, "/api/last.mp4", dir.path / "all.mp4", done["last"]["bytes"].get<size_t>());
  ASSERT_FALSE(p.contains("error")) << p.dump();
  EXPECT_EQ(p["streams"][0]["codec_name"], "h264");
  EXPECT_EQ(p["streams"][0]["pix_fmt"], "yuv420p");
  EXPECT_EQ(p["streams"][0]["width"], 320);
  EXPECT_EQ(p["streams"][0]["height"], 240);
  EXPECT_EQ(std::stol(p["streams"][0]["nb_read_frames"].get<std::string>()), frames);
  size_t mp4s = 0;  // the folder given keeps both
  for (const auto& e : fs::directory_iterator(dir.path / "clips")) mp4s += e.path().extension() == ".mp4";
  EXPECT_EQ(mp4s, 2u);
  EXPECT_TRUE(live.session->running());
}

TEST(SaveLastRoute, BadBodiesGet400NamingTheField) {
  Live live;
  live.wait_state();
  for (const char* body : {R"({"seconds": 0})", R"({"seconds": 61})", R"({"seconds": -1})", R"({"seconds": "all"})",
                           R"({"seconds": null, "x": 1})"}) {
    Answer a = post(live, body);
    EXPECT_EQ(a.status, 400) << body;
    const std::string field = std::string(body).find("\"x\"") != std::string::npos ? "x" : "seconds";
    EXPECT_EQ(a.body["field"], field) << body << " -> " << a.body.dump();
    EXPECT_FALSE(a.body.value("error", "").empty());
  }
  EXPECT_EQ(post(live, R"({"width": 161})").body["field"], "width");
  EXPECT_EQ(post(live, R"({"width": 8})").body["field"], "width");
  EXPECT_EQ(post(live, R"({"height": 99999})").body["field"], "height");
  EXPECT_EQ(post(live, R"({"camera": "moon"})").body["field"], "camera");
  EXPECT_EQ(post(live, R"({"overlay": "yes"})").body["field"], "overlay");
  EXPECT_EQ(post(live, R"({"seconds": )").status, 400);
  EXPECT_EQ(post(live, R"([20])").status, 400);
  auto c = live.client();
  auto get = c.Get("/api/save_last");
  ASSERT_TRUE(get);
  EXPECT_EQ(get->status, 405);
  EXPECT_FALSE(save_state(live)["busy"].get<bool>());
  EXPECT_TRUE(live.session->running());
}

TEST(SaveLastRoute, WithoutFfmpegAnswers503NamingTheProgram) {
  Live live(true, 16, [](ServerOptions& o) { o.ffmpeg = "set-inspector-no-such-ffmpeg"; });
  live.wait_state();
  ASSERT_TRUE(live.wait_scenario_time(0.2));
  Answer a = post(live, R"({"seconds": 1})");
  EXPECT_EQ(a.status, 503);
  EXPECT_NE(a.body.value("error", "").find("set-inspector-no-such-ffmpeg"), std::string::npos) << a.body;
  json s = save_state(live);
  EXPECT_FALSE(s["busy"].get<bool>());
  EXPECT_NE(s.value("error", "").find("no-such-ffmpeg"), std::string::npos) << s;
  EXPECT_FALSE(s.contains("last"));
  EXPECT_EQ(post(live, R"({"seconds": 1})").status, 503);  // not stuck "busy"
  EXPECT_TRUE(live.session->running());
}

// An encoder that takes nothing until the test opens its gate holds the clip "being made" for as
// long as the test needs, whatever the machine's speed; then it fails like a full disk.
TEST(SaveLastRoute, WhileOneIsBeingMadeASecondAnswers409AndTheSimRunsOn) {
  TempDir dir;
  const fs::path gate = dir.path / "gate";
  fs::path fake = dir.write("gated-ffmpeg.sh", "#!/bin/sh\nwhile [ ! -e " + video::test::quoted(gate.string()) +
                                                   " ]; do sleep 0.05; done\ncat >/dev/null\n"
                                                   "echo 'No space left on device' >&2\nexit 1\n");
  fs::permissions(fake, fs::perms::owner_all);
  struct OpenGate {  // whatever happens below, the encoder is let go before the server stops
    fs::path gate;
    ~OpenGate() { std::ofstream(gate) << "open"; }
  } open_gate{gate};
  Live live(true, 16, [&](ServerOptions& o) {
    o.ffmpeg = fake.string();
    o.recording_dir = dir.path / "clips";
  });
  live.wait_state();
  ASSERT_TRUE(live.wait_scenario_time(2.0));
  Answer first = post(live, R"({"seconds": 20, "width": 320, "height": 240})");
  ASSERT_EQ(first.status, 202) << first.body.dump();
  Answer second = post(live, R"({"seconds": 5})");
  EXPECT_EQ(second.status, 409);
  EXPECT_NE(second.body.value("error", "").find("being made"), std::string::npos) << second.body;
  json busy = save_state(live);
  EXPECT_TRUE(busy["busy"].get<bool>());
  EXPECT_EQ(busy["frames_total"], first.body["frames"]);
  auto c = live.client();
  auto r = c.Get("/api/last.mp4");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_NE(json::parse(r->body).value("error", "").find("being made"), std::string::npos);

  // The clip re-renders from the buffer: the sim keeps stepping while it is stuck on its encoder.
  const double t0 = live.session->status().scenario_time;
  EXPECT_TRUE(live.wait_scenario_time(t0 + 1.0));
  EXPECT_TRUE(save_state(live)["busy"].get<bool>());

  std::ofstream(gate) << "open";
  json done = wait_saved(live);
  EXPECT_FALSE(done.contains("last"));
  EXPECT_NE(done.value("error", "").find("failed"), std::string::npos) << done;
  for (const auto& e : fs::directory_iterator(dir.path / "clips")) ADD_FAILURE() << "left behind: " << e.path();
  r = c.Get("/api/last.mp4");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_TRUE(live.session->running());
}

TEST(SaveLastRoute, TheTemporaryFolderKeepsOnlyTheLastClipAndGoesWithTheServer) {
  fs::path folder;
  {
    Live live;
    live.wait_state();
    ASSERT_TRUE(live.wait_scenario_time(0.5));
    for (int k = 0; k < 2; ++k) {
      ASSERT_EQ(post(live, R"({"seconds": 0.2, "width": 64, "height": 48})").status, 202);
      json done = wait_saved(live);
      ASSERT_TRUE(done.contains("last")) << done.dump();
    }
    folder = live.server->save_last_folder();
    ASSERT_FALSE(folder.empty());
    size_t files = 0;
    for (const auto& e : fs::directory_iterator(folder)) files += e.is_regular_file();
    EXPECT_EQ(files, 1u);
  }
  EXPECT_FALSE(fs::exists(folder)) << folder;
}

}  // namespace
}  // namespace set::web::test
