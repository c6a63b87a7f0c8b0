#pragma once
// H.264 MP4 through the `ffmpeg` program, fed raw RGB frames over a pipe (docs/formats.md, "Videos").
//
// Why the program and not libavcodec: it is MuJoCo's own documented path, one Debian package
// (`ffmpeg`, which also brings `ffprobe` for the tests), no ABI to track, and the encoder runs in
// its own process, so it encodes on the second core while this process simulates and renders.
//
// ffmpeg is started with posix_spawn so that it inherits nothing but its stdin (the frame pipe),
// stdout (/dev/null) and stderr (an anonymous memory file we read for error messages): every other
// descriptor (the web server's accepted sockets, which are not close-on-exec) is closed in the
// child. It gets a default signal mask and dispositions and its own process group, so a Ctrl-C
// meant for us does not finalize a half file behind our back.
//
// The file is written to a temporary name beside the target and renamed onto it only when ffmpeg
// exits 0; any failure (or destruction before finish()) removes it. SIGPIPE is ignored process-wide
// from the first writer on: a dying ffmpeg turns into an error here, not a killed process.
#include <sys/types.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace set::video {

struct VideoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Mp4Options {
  int width = 640, height = 480;  // even, 16..4096
  int fps = 30;                   // 1..240
  std::string ffmpeg = "ffmpeg";  // program name (looked up on PATH) or path
  std::string preset = "veryfast";
  int crf = 18;                   // x264 quality (lower: better); 18 is visually lossless for renders
  bool flip_vertical = true;      // frames arrive bottom row first (OpenGL), as mjr_readPixels gives them
};

// Throws VideoError unless the size is even and within 16..4096 and fps within 1..240.
void check_video_format(int width, int height, int fps);

// Throws VideoError unless `out` names a file that can be created: its folder exists and is
// writable, and it is not a folder itself. Creates nothing.
void check_output_path(const std::filesystem::path& out);

// The ffmpeg program's first version line, or "" when it cannot be run (not installed).
std::string ffmpeg_version(const std::string& program = "ffmpeg");

class Mp4Writer {
 public:
  // Checks the format and path, creates the temporary file and starts ffmpeg. Throws VideoError
  // (nothing is left behind), with install advice when ffmpeg is missing.
  Mp4Writer(const std::filesystem::path& out, const Mp4Options& options);
  ~Mp4Writer();  // abort() unless finish() succeeded
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  // One frame: width × height × 3 bytes of RGB. Throws VideoError if ffmpeg has stopped (with its
  // message); the writer is then aborted.
  void write_frame(const unsigned char* rgb);
  // Closes the pipe, waits for ffmpeg and renames the file onto the target. Throws VideoError
  // (file removed) when ffmpeg fails or no frame was written.
  void finish();
  // Stops ffmpeg and removes the temporary file. Safe to call more than once.
  void abort();

  long frames() const { return frames_; }
  const Mp4Options& options() const { return options_; }
  const std::filesystem::path& target() const { return out_; }
  const std::filesystem::path& temporary() const { return tmp_; }
  pid_t pid() const { return pid_; }

 private:
  std::string ffmpeg_messages() const;  // what ffmpeg wrote to stderr, trimmed
  int wait_child();                      // exit status (or 128 + signal)

  Mp4Options options_;
  std::filesystem::path out_, tmp_;
  int pipe_ = -1, log_ = -1;
  pid_t pid_ = -1;
  long frames_ = 0;
  bool done_ = false;
};

}  // namespace set::video
