#pragma once
// The dashboard's "save the last 20 s": copies the last seconds of the live session's state history
// (engine/live/session/state_history.h) and re-renders them into an MP4 on a thread of its own, with its
// own GL context, while the sim and the live video run on. One clip at a time; the last finished
// one is kept for download until the next replaces it. Every method is thread-safe.
//
// The render thread and the ffmpeg it starts run at a lower CPU priority (nice, default +5): on a
// machine with few cores the sim keeps real time and the clip takes longer instead. +10 keeps the
// live stream a little smoother but starves the clip under load (docs/dashboard.md, "Save the last 20 s").
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "engine/live/session/session.h"
#include "engine/live/video/output_folder.h"
#include "engine/live/video/session_recorder.h"  // RecorderBusy

namespace set::video {

struct LastSecondsOptions {
  // Where the MP4s go (each kept); empty: a fresh temporary folder that holds only the last one
  // and is removed with the saver.
  std::filesystem::path dir;
  std::string ffmpeg = "ffmpeg";
  std::string preset = "veryfast";
  int crf = 20;
  int nice = 5;  // added to the render thread's and ffmpeg's niceness (0: as the server)
};

struct SaveLastRequest {
  double seconds = 20;  // at most the history's length; fewer if less is buffered
  int width = 640, height = 480;
  std::string camera = "track";
  bool overlay = true;
};

struct SavedClip {
  uint64_t number = 0;  // 1, 2, ... per clip started
  std::filesystem::path file;
  long frames = 0;
  double duration = 0;  // s = frames / fps
  uintmax_t bytes = 0;
  double render_seconds = 0;  // wall time from start() to the finished file
  int width = 0, height = 0;
  std::string camera;
};

struct SaveJob {
  uint64_t number = 0;
  long frames = 0;
  double duration = 0;      // s
  double from = 0, to = 0;  // s, scenario times of the first and last frame
};

struct SaveLastStatus {
  bool busy = false;
  uint64_t number = 0;       // the clip being made (while busy)
  long done = 0, total = 0;  // frames written / to write (while busy)
  std::string error;         // the last failure ("" if none)
  std::optional<SavedClip> last;
};

// A clip shows every stride-th entry of the history, at most kMaxClipFps frames a second: the
// 50 Hz history makes 25 fps clips.
constexpr double kMaxClipFps = 30;
int clip_stride(double history_rate);
int clip_fps(double history_rate);

class LastSecondsSaver {
 public:
  LastSecondsSaver(const session::Session& session, LastSecondsOptions options = {});
  ~LastSecondsSaver();  // cancels a clip being made, removes the temporary folder
  LastSecondsSaver(const LastSecondsSaver&) = delete;
  LastSecondsSaver& operator=(const LastSecondsSaver&) = delete;

  // Copies the last request.seconds of history now and returns once ffmpeg runs. Throws
  // RecorderBusy while a clip is being made or when nothing is buffered yet, std::invalid_argument
  // for a bad camera or size (naming the field), VideoError when the folder cannot be written or
  // ffmpeg does not start.
  SaveJob start(const SaveLastRequest& request);
  SaveLastStatus status() const;
  std::optional<SavedClip> last() const;
  // Waits until no clip is being made or the timeout passes; true if none is.
  bool wait_idle(std::chrono::milliseconds timeout) const;
  std::filesystem::path folder_in_use() const;

 private:

  const session::Session& session_;
  LastSecondsOptions options_;
  mutable std::mutex mutex_;
  mutable std::condition_variable idle_cv_;
  bool busy_ = false;
  OutputFolder folder_;  // made on first use (mutex_ held)
  uint64_t count_ = 0;
  long done_ = 0, total_ = 0;
  std::string error_;
  std::optional<SavedClip> last_;
  std::atomic<bool> cancel_{false};
  std::thread worker_;
};

}  // namespace set::video
