// The dashboard's record button over HTTP: POST /api/record starts and stops a recording of the
// live video, GET /api/recording.mp4 hands out the MP4 (H.264, yuv420p, the video's size, as long
// as the sim time that passed), and every way it can go wrong answers a JSON error.
#include "tests/live/video_support.h"
#include "tests/web/live_server.h"

namespace set::web::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using video::test::TempDir;

// Under load the encoder may start after the sim has moved on: wait for recorded frames too.
void wait_recorded(const Live& live, double seconds) {
  if (!live.wait_for([&] { return live.get_json("/api/state")["recording"].value("duration", 0.0) >= seconds; }, 30s))
    ADD_FAILURE() << "the recording did not reach " << seconds << " s";
}

TEST(RecordRoute, StartStopGivesAnMp4OfTheSimTimeThatPassedForDownload) {
  TempDir dir;
  Live live(true, 16, [&](ServerOptions& o) { o.recording_dir = dir.path / "recordings"; });
  live.wait_state();
  const Answer none = live.get("/api/recording.mp4");  // nothing made yet
  EXPECT_EQ(none.status, 404);
  EXPECT_TRUE(none.body.contains("error"));

  Answer started = live.post("/api/record", R"({"action": "start"})");
  ASSERT_EQ(started.status, 200) << started.body.dump();
  double t_start = started.body["time"].get<double>();
  EXPECT_TRUE(live.get_json("/api/state")["recording"]["recording"].get<bool>());
  Answer again = live.post("/api/record", R"({"action": "start"})");
  EXPECT_EQ(again.status, 409);
  EXPECT_NE(again.body["error"].get<std::string>().find("already recording"), std::string::npos);

  // A frame rendered after the start (newer than the one shown when it answered) is recorded: the
  // recording's first frame is no later than it.
  auto frame_time = [&] { return live.get_json("/api/state")["video"].value("frame_time", -1.0); };
  const double shown_at_start = frame_time();
  double first_seen = shown_at_start;
  EXPECT_TRUE(live.wait_for([&] { return (first_seen = frame_time()) > shown_at_start; }, 30s));
  EXPECT_TRUE(live.wait_scenario_time(t_start + 1.5));  // nobody watches the stream: the recording alone keeps frames coming
  const double last_seen = frame_time();  // rendered before the stop: the recording's last frame is no earlier
  double t_stop = live.session->status().scenario_time;
  Answer stopped = live.post("/api/record", R"({"action": "stop"})");
  ASSERT_EQ(stopped.status, 200) << stopped.body.dump();
  double span = t_stop - t_start;
  long frames = stopped.body["frames"].get<long>();
  // 30 fps of sim time from the first frame rendered after the start to the last before the stop:
  // at least the frames between the two seen here, at most the sim time that passed and a margin.
  EXPECT_GE(frames, static_cast<long>(std::floor(30 * (last_seen - first_seen)))) << first_seen << " " << last_seen;
  EXPECT_GE(last_seen - first_seen, 0.75) << "the frames seen span at least half of the 1.5 s recorded";
  EXPECT_LE(frames, std::lround(30 * (span + 0.5)));
  EXPECT_DOUBLE_EQ(stopped.body["duration"].get<double>(), frames / 30.0);
  EXPECT_EQ(live.post("/api/record", R"({"action": "stop"})").status, 409);  // nothing records now

  json rec = live.get_json("/api/state")["recording"];
  EXPECT_FALSE(rec["recording"].get<bool>());
  ASSERT_TRUE(rec.contains("last"));
  const fs::path file = dir.path / "download.mp4";
  json p = probe_download(live, rec["last"]["url"], file, rec["last"]["bytes"].get<size_t>());
  expect_playable_mp4(p, file, 320, 240, frames);
  // One byte range: 206 with that part (its end cut to the file's); one past the end: 416 in JSON.
  const size_t bytes = rec["last"]["bytes"].get<size_t>();
  std::ifstream in(file, std::ios::binary);
  const std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto c = live.client();
  const std::string url = rec["last"]["url"];
  auto part = c.Get(url.c_str(), {{"Range", "bytes=" + std::to_string(bytes - 100) + "-" + std::to_string(bytes + 5000)}});
  ASSERT_TRUE(part);
  EXPECT_EQ(part->status, 206);
  EXPECT_EQ(part->get_header_value("Content-Range"),
            "bytes " + std::to_string(bytes - 100) + "-" + std::to_string(bytes - 1) + "/" + std::to_string(bytes));
  EXPECT_EQ(part->body, whole.substr(bytes - 100));
  auto past = c.Get(url.c_str(), {{"Range", "bytes=" + std::to_string(bytes) + "-"}});
  ASSERT_TRUE(past);
  EXPECT_EQ(past->status, 416);
  EXPECT_EQ(past->get_header_value("Content-Range"), "bytes */" + std::to_string(bytes));
  EXPECT_EQ(json::parse(past->body, nullptr, false).value("status", 0), 416) << past->body;

  // A second recording: a new number, served from now on; the folder given keeps both.
  ASSERT_EQ(live.post("/api/record", R"({"action": "start"})").status, 200);
  EXPECT_TRUE(live.wait_scenario_time(t_stop + 0.6));
  wait_recorded(live, 0.1);
  Answer second = live.post("/api/record", R"({"action": "stop"})");
  ASSERT_EQ(second.status, 200) << second.body.dump();
  EXPECT_EQ(second.body["number"].get<int>(), stopped.body["number"].get<int>() + 1);
  auto newer = live.client().Get("/api/recording.mp4");
  ASSERT_TRUE(newer);
  EXPECT_EQ(newer->body.size(), second.body["bytes"].get<size_t>());
  size_t mp4s = 0;
  for (const auto& e : fs::directory_iterator(dir.path / "recordings")) mp4s += e.path().extension() == ".mp4";
  EXPECT_EQ(mp4s, 2u);
}

TEST(RecordRoute, TheTemporaryFolderKeepsOnlyTheLastRecordingAndGoesWithTheServer) {
  fs::path folder;
  {
    Live live;
    live.wait_state();
    for (int k = 0; k < 2; ++k) {
      double t0 = live.session->status().scenario_time;
      ASSERT_EQ(live.post("/api/record", R"({"action": "start"})").status, 200);
      EXPECT_TRUE(live.wait_scenario_time(t0 + 0.4));
      wait_recorded(live, 0.1);
      ASSERT_EQ(live.post("/api/record", R"({"action": "stop"})").status, 200);
    }
    folder = live.server->recorder_folder();
    ASSERT_FALSE(folder.empty());
    size_t files = 0;
    for (const auto& e : fs::directory_iterator(folder)) files += e.is_regular_file();
    EXPECT_EQ(files, 1u);
  }
  EXPECT_FALSE(fs::exists(folder)) << folder;
}

TEST(RecordRoute, BadBodiesGet400NamingTheField) {
  Live live;
  live.wait_state();
  EXPECT_EQ(live.post("/api/record", R"({"action": "rewind"})").body["field"], "action");
  EXPECT_EQ(live.post("/api/record", R"({})").body["field"], "action");
  Answer extra = live.post("/api/record", R"({"action": "start", "fps": 60})");
  EXPECT_EQ(extra.status, 400);
  EXPECT_EQ(extra.body["field"], "fps");
  EXPECT_EQ(live.post("/api/record", R"({"action": )").status, 400);
  EXPECT_FALSE(live.get_json("/api/state")["recording"]["recording"].get<bool>());
}

TEST(RecordRoute, WithoutFfmpegStartAnswers503NamingTheProgram) {
  Live live(true, 16, [](ServerOptions& o) { o.ffmpeg = "set-inspector-no-such-ffmpeg"; });
  live.wait_state();
  Answer a = live.post("/api/record", R"({"action": "start"})");
  EXPECT_EQ(a.status, 503);
  EXPECT_NE(a.body["error"].get<std::string>().find("set-inspector-no-such-ffmpeg"), std::string::npos) << a.body;
  json rec = live.get_json("/api/state")["recording"];
  EXPECT_FALSE(rec["recording"].get<bool>());
  EXPECT_NE(rec["error"].get<std::string>().find("no-such-ffmpeg"), std::string::npos);
  EXPECT_EQ(live.post("/api/record", R"({"action": "stop"})").status, 409);
  EXPECT_TRUE(live.session->running());
}

TEST(RecordRoute, AnUnwritableFolderAnswers503NamingIt) {
  TempDir dir;
  fs::path blocked = dir.write("not-a-folder", "x");  // a file where the folder should be
  Live live(true, 16, [&](ServerOptions& o) { o.recording_dir = blocked / "recordings"; });
  live.wait_state();
  Answer a = live.post("/api/record", R"({"action": "start"})");
  EXPECT_EQ(a.status, 503);
  EXPECT_NE(a.body["error"].get<std::string>().find("not-a-folder"), std::string::npos) << a.body;
}

TEST(RecordRoute, AnEncoderThatDiesMidwayMakesStopAnswer500AndKeepsNothing) {
  TempDir dir;
  // Reads a little, complains and exits: like a disk that fills up under ffmpeg.
  fs::path fake = dir.write("dying-ffmpeg.sh",
                            "#!/bin/sh\nhead -c 300000 >/dev/null\necho 'No space left on device' >&2\nexit 1\n");
  fs::permissions(fake, fs::perms::owner_all);
  Live live(true, 16, [&](ServerOptions& o) {
    o.ffmpeg = fake.string();
    o.recording_dir = dir.path / "recordings";
  });
  live.wait_state();
  double t0 = live.session->status().scenario_time;
  ASSERT_EQ(live.post("/api/record", R"({"action": "start"})").status, 200);
  EXPECT_TRUE(live.wait_scenario_time(t0 + 1.0));  // 30 frames of 230 kB: the fake is gone after two
  Answer a = live.post("/api/record", R"({"action": "stop"})");
  EXPECT_EQ(a.status, 500);
  EXPECT_NE(a.body["error"].get<std::string>().find("recording failed"), std::string::npos) << a.body;
  json rec = live.get_json("/api/state")["recording"];
  EXPECT_FALSE(rec["recording"].get<bool>());
  EXPECT_FALSE(rec.contains("last"));
  EXPECT_FALSE(rec.value("error", "").empty());
  for (const auto& e : fs::directory_iterator(dir.path / "recordings")) ADD_FAILURE() << "left behind: " << e.path();
  auto c = live.client();
  auto r = c.Get("/api/recording.mp4");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_EQ(live.post("/api/record", R"({"action": "start"})").status, 200);  // it can try again
}

}  // namespace
}  // namespace set::web::test
