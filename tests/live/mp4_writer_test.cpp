// The MP4 writer: the ffmpeg program fed raw RGB over a pipe, isolated from our descriptors.
#include "engine/live/video/mp4_writer.h"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include <algorithm>

#include "tests/live/video_support.h"

namespace set::video {
namespace {

using namespace set::video::test;

// A bottom-row-first frame: the top half of the picture red, the bottom half blue, a white square
// that moves right with k.
std::vector<unsigned char> test_frame(int w, int h, int k) {
  std::vector<unsigned char> rgb(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y) {
    const bool top = y >= h / 2;  // OpenGL order: the last rows are the top of the picture
    for (int x = 0; x < w; ++x) {
      unsigned char* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
      p[0] = top ? 220 : 20, p[1] = 30, p[2] = top ? 20 : 220;
      if (x >= 2 * k && x < 2 * k + 8 && y >= 4 && y < 12) p[0] = p[1] = p[2] = 250;
    }
  }
  return rgb;
}

TEST(Mp4Writer, WritesH264Yuv420pFaststartWithTheFramesAskedFor) {
  ASSERT_TRUE(have_program("ffprobe")) << "install ffmpeg (it brings ffprobe)";
  TempDir dir;
  const fs::path out = dir.path / "clip.mp4";
  Mp4Options o;
  o.width = 64, o.height = 48, o.fps = 10;
  {
    Mp4Writer w(out, o);
    EXPECT_TRUE(fs::exists(w.temporary()));
    EXPECT_FALSE(fs::exists(out)) << "the target appears only when finished";
    for (int k = 0; k < 25; ++k) w.write_frame(test_frame(64, 48, k).data());
    w.finish();
    EXPECT_EQ(w.frames(), 25);
  }
  ASSERT_TRUE(fs::exists(out));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"clip.mp4"}) << "no temporary file left";
  nlohmann::json p = probe(out);
  expect_h264_yuv420p(p, 64, 48);
  const auto& s = p["streams"][0];
  EXPECT_EQ(s["r_frame_rate"], "10/1");
  EXPECT_EQ(std::stol(s["nb_read_frames"].get<std::string>()), 25);
  EXPECT_NEAR(std::stod(p["format"]["duration"].get<std::string>()), 2.5, 0.1 + 1e-9);
  expect_index_before_data(out);

  // Rows arrive bottom first: the decoded picture has red on top, blue below, and the square at frame 10.
  auto rgb = decode_frame(out, 10, 64, 48);
  ASSERT_EQ(rgb.size(), 64u * 48u * 3u);
  const unsigned char* top = &rgb[(5 * 64 + 40) * 3];
  const unsigned char* bottom = &rgb[(40 * 64 + 40) * 3];
  EXPECT_GT(top[0], 150);
  EXPECT_LT(top[2], 80);
  EXPECT_GT(bottom[2], 150);
  EXPECT_LT(bottom[0], 80);
  EXPECT_GE(psnr(rgb, flipped(test_frame(64, 48, 10), 64, 48)), 30.0);
}

TEST(Mp4Writer, RefusesOddSizesAndUnwritablePathsBeforeStarting) {
  TempDir dir;
  Mp4Options o;
  o.width = 65, o.height = 48;
  EXPECT_THROW(Mp4Writer(dir.path / "a.mp4", o), VideoError);
  try {
    check_video_format(641, 480, 30);
    FAIL();
  } catch (const VideoError& e) {
    EXPECT_NE(std::string(e.what()).find("even"), std::string::npos) << e.what();
  }
  EXPECT_THROW(check_video_format(640, 480, 0), VideoError);
  o.width = 64;
  EXPECT_THROW(Mp4Writer(dir.path / "no-such-folder" / "a.mp4", o), VideoError);
  EXPECT_THROW(Mp4Writer(dir.path, o), VideoError);  // a folder
  EXPECT_THROW(Mp4Writer("", o), VideoError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Mp4Writer, SaysSoWhenFfmpegIsMissingAndLeavesNothing) {
  TempDir dir;
  Mp4Options o;
  o.width = 64, o.height = 48;
  o.ffmpeg = "set-no-such-ffmpeg";
  try {
    Mp4Writer w(dir.path / "a.mp4", o);
    FAIL() << "started a program that does not exist";
  } catch (const VideoError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("not installed"), std::string::npos) << m;
    EXPECT_NE(m.find("apt-get install"), std::string::npos) << m;
  }
  EXPECT_TRUE(dir.entries().empty());
  EXPECT_EQ(ffmpeg_version("set-no-such-ffmpeg"), "");
  EXPECT_NE(ffmpeg_version().find("ffmpeg version"), std::string::npos);
}

TEST(Mp4Writer, AnEncoderThatDiesIsAnErrorNotASignalAndTheFileIsRemoved) {
  TempDir dir;
  Mp4Options o;
  o.width = 640, o.height = 480;
  o.ffmpeg = "false";  // exits at once: the next write meets a closed pipe (SIGPIPE is ignored)
  Mp4Writer w(dir.path / "a.mp4", o);
  auto frame = test_frame(640, 480, 0);
  EXPECT_THROW(
      {
        for (int k = 0; k < 50; ++k) w.write_frame(frame.data());
        w.finish();
      },
      VideoError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Mp4Writer, AbortedOrUnfinishedWritersRemoveTheirFile) {
  TempDir dir;
  Mp4Options o;
  o.width = 64, o.height = 48;
  {
    Mp4Writer w(dir.path / "a.mp4", o);
    w.write_frame(test_frame(64, 48, 0).data());
  }  // destroyed without finish()
  {
    Mp4Writer w(dir.path / "b.mp4", o);
    EXPECT_THROW(w.finish(), VideoError);  // no frames
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Mp4Writer, TheEncoderInheritsNoDescriptorsBesidesStdio) {
  TempDir dir;
  // Descriptors that a child would inherit: a socket and a file, neither close-on-exec (as
  // cpp-httplib 0.11.4's accepted sockets).
  // High numbers, so they cannot be confused with what the stand-in opens itself.
  int s0 = socket(AF_INET, SOCK_STREAM, 0), f0 = open((dir.path / "held").c_str(), O_WRONLY | O_CREAT, 0644);
  ASSERT_GE(s0, 0);
  ASSERT_GE(f0, 0);
  const int sock = dup2(s0, 57), file = dup2(f0, 58);
  close(s0);
  close(f0);
  ASSERT_EQ(sock, 57);
  ASSERT_EQ(file, 58);
  // A stand-in encoder: lists its open descriptors into the output file (its last argument).
  const fs::path fake = dir.write("fake-ffmpeg.sh",
                                  "#!/bin/sh\nfor last; do :; done\nls /proc/self/fd > \"$last\"\n"
                                  "cat > /dev/null\n");
  chmod(fake.c_str(), 0755);
  Mp4Options o;
  o.width = 64, o.height = 48;
  o.ffmpeg = fake.string();
  {
    Mp4Writer w(dir.path / "fds.txt", o);
    w.write_frame(test_frame(64, 48, 0).data());
    w.finish();
  }
  close(sock);
  close(file);
  std::ifstream in(dir.path / "fds.txt");
  std::vector<int> fds;
  for (int fd; in >> fd;) fds.push_back(fd);
  // ls itself opens one descriptor for the directory it lists; the shell reads the script on one.
  // The held socket and file must not be there.
  EXPECT_EQ(std::count(fds.begin(), fds.end(), sock), 0);
  EXPECT_EQ(std::count(fds.begin(), fds.end(), file), 0);
  for (int fd : {0, 1, 2}) EXPECT_EQ(std::count(fds.begin(), fds.end(), fd), 1) << fd;
  EXPECT_LE(fds.size(), 5u);
}

}  // namespace
}  // namespace set::video
