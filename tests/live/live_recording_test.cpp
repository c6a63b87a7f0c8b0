// Live recordings (the dashboard's record button): frames pushed at irregular wall-clock times
// land on a constant-fps timeline in sim time.
#include "engine/live/video/live_recording.h"

#include "tests/live/video_support.h"

namespace set::video {
namespace {

using namespace set::video::test;

std::vector<unsigned char> gray(int w, int h, unsigned char v) { return std::vector<unsigned char>(size_t(w) * h * 3, v); }

TEST(LiveRecording, LaysIrregularFramesOnASimTimeTimeline) {
  TempDir dir;
  LiveRecordingOptions o;
  o.fps = 20;
  o.queue_frames = 256;  // pushed all at once here, not at the render loop's pace: keep every one
  LiveRecording rec(dir.path / "live.mp4", 64, 48, o);
  // 2 s of sim time: frames every 25 ms (more than the video needs), then a stretch at 10 fps
  // (the renderer fell behind), then a reset (sim time restarts at 0), then 0.5 s more.
  for (double t = 0; t < 1.0 - 1e-9; t += 0.025) EXPECT_TRUE(rec.push(gray(64, 48, 60).data(), t));
  for (double t = 1.0; t < 2.0 - 1e-9; t += 0.1) EXPECT_TRUE(rec.push(gray(64, 48, 120).data(), t));
  for (double t = 0.0; t < 0.5 - 1e-9; t += 0.05) EXPECT_TRUE(rec.push(gray(64, 48, 200).data(), t));
  EXPECT_NEAR(rec.duration(), 2.5, 0.1);
  LiveRecordingSummary s = rec.stop();
  EXPECT_EQ(s.file, dir.path / "live.mp4");
  EXPECT_NEAR(s.frames, 50, 2);
  EXPECT_EQ(s.pushed, 40 + 10 + 10);
  EXPECT_GE(s.dropped, 15);   // two pushes per slot in the first second
  EXPECT_GE(s.repeated, 8);   // one filler per slot at 10 fps
  nlohmann::json p = probe(s.file);
  ASSERT_FALSE(p.contains("error")) << p.dump();
  EXPECT_EQ(p["streams"][0]["codec_name"], "h264");
  EXPECT_EQ(p["streams"][0]["pix_fmt"], "yuv420p");
  EXPECT_EQ(std::stol(p["streams"][0]["nb_read_frames"].get<std::string>()), s.frames);
  // The last stretch (after the reset) is the brightest.
  auto last = decode_frame(s.file, s.frames - 1, 64, 48);
  ASSERT_FALSE(last.empty());
  EXPECT_NEAR(last[1000], 200, 6);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"live.mp4"});
}

TEST(LiveRecording, StopsAtItsLengthCapAndCancelRemovesTheFile) {
  TempDir dir;
  LiveRecordingOptions o;
  o.fps = 10;
  o.max_seconds = 0.5;
  {
    LiveRecording rec(dir.path / "a.mp4", 64, 48, o);
    bool accepted = true;
    int n = 0;
    for (double t = 0; t < 2 && accepted; t += 0.1, ++n) accepted = rec.push(gray(64, 48, 90).data(), t);
    EXPECT_FALSE(accepted);
    EXPECT_EQ(n, 6);  // slots 0..4, then refused
    rec.cancel();
    EXPECT_FALSE(rec.active());
  }
  {
    LiveRecording rec(dir.path / "b.mp4", 64, 48, o);
    EXPECT_THROW(rec.stop(), VideoError);  // nothing pushed
  }
  EXPECT_TRUE(dir.entries().empty());
  EXPECT_THROW(LiveRecording(dir.path / "c.mp4", 65, 48, o), VideoError);
}

}  // namespace
}  // namespace set::video
