#pragma once
// A recording of a live session (the dashboard's record button): the render loop pushes every
// frame it renders together with that frame's sim time; the frames are laid on a constant-fps
// timeline in sim time, so the MP4 plays at the session's sim speed whatever the render loop's
// wall-clock rate. A frame that lands on a slot already written is dropped; a gap (rendering fell
// behind) is filled by repeating the previous frame; sim time going backwards (a reset) starts a
// new stretch right after the last frame.
//
// push() only copies the frame into a short queue: a worker thread feeds ffmpeg (Mp4Writer:
// isolated from the server's sockets), so the render loop never waits on the encoder. When the
// queue is full the frame is dropped (and counted) rather than blocking.
//
// Use from web/ (sketch):
//   POST /api/record/start  -> recording = std::make_unique<LiveRecording>(tmp_dir / "live.mp4", w, h);
//   render loop, per frame  -> if (auto* r = recording.get()) r->push(renderer->rgb().data(), frame_sim_time);
//   POST /api/record/stop   -> auto summary = recording->stop();   // then serve summary.file for download
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/live/video/mp4_writer.h"

namespace set::video {

struct LiveRecordingOptions {
  int fps = 30;
  double max_seconds = 600;  // push() refuses frames past this much video
  double max_gap = 2.0;      // s: a longer jump forward in sim time between two pushes is not filled (a new stretch starts)
  size_t queue_frames = 8;   // frames waiting for the encoder before push() drops
  std::string ffmpeg = "ffmpeg";
  std::string preset = "veryfast";
  int crf = 20;
};

struct LiveRecordingSummary {
  std::filesystem::path file;
  long frames = 0;           // in the MP4
  double duration = 0;       // s = frames / fps
  long pushed = 0;           // frames given to push()
  long dropped = 0;          // pushed but not used (same slot, queue full, after max_seconds)
  long repeated = 0;         // written again to fill gaps
};

class LiveRecording {
 public:
  // Starts ffmpeg now. rgb frames must be width × height (even sizes). Throws VideoError.
  LiveRecording(const std::filesystem::path& out, int width, int height, LiveRecordingOptions options = {});
  ~LiveRecording();  // cancel() unless stop() ran
  LiveRecording(const LiveRecording&) = delete;
  LiveRecording& operator=(const LiveRecording&) = delete;

  // Thread-safe. rgb: width × height × 3 bytes, bottom row first (Renderer::rgb()). sim_time in s.
  // False once the recording is full, stopped or failed (see error()).
  bool push(const unsigned char* rgb, double sim_time);
  // Writes what is queued, finishes the MP4 and returns what it holds. Throws VideoError (the file
  // is then removed), e.g. when no frame was pushed.
  LiveRecordingSummary stop();
  // Stops and removes the file.
  void cancel();

  bool active() const;
  double duration() const;  // s of video so far
  std::string error() const;  // "" unless the encoder failed
  int width() const { return width_; }
  int height() const { return height_; }
  int fps() const { return options_.fps; }

 private:
  struct Item {
    std::vector<unsigned char> rgb;
    long repeat_before = 0;  // copies of the previous frame to write first
  };
  void run();

  LiveRecordingOptions options_;
  int width_, height_;
  std::unique_ptr<Mp4Writer> writer_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Item> queue_;
  bool stopping_ = false, stopped_ = false, started_ = false;
  double t0_ = 0, last_t_ = 0, offered_t_ = 0;  // offered_t_: sim time of the last push, kept or not
  long next_slot_ = 0;      // the timeline slot the next written frame takes
  long written_ = 0, pushed_ = 0, dropped_ = 0, repeated_ = 0;
  std::string error_;
  std::thread worker_;
};

}  // namespace set::video
