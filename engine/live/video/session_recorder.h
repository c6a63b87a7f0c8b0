#pragma once
// The dashboard's record button: one recording at a time of what the live render loop renders
// (a render::FrameSink), laid on a sim-time timeline by LiveRecording; the last finished MP4 is
// kept for download until the next one replaces it. HTTP threads start and stop it, the render
// thread feeds it; every method is thread-safe.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include "engine/live/render/frame_sink.h"
#include "engine/live/video/output_folder.h"
#include "engine/live/video/live_recording.h"

namespace set::video {

// A request that does not fit the recorder's state: already recording, nothing to stop.
struct RecorderBusy : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SessionRecorderOptions {
  // Where the MP4s go (each kept); empty: a fresh folder under the system's temporary folder that
  // holds only the last one and is removed with the recorder.
  std::filesystem::path dir;
  LiveRecordingOptions live;
};

struct FinishedRecording {
  uint64_t number = 0;  // 1, 2, ... per finished recording
  std::filesystem::path file;
  long frames = 0;
  double duration = 0;  // s
  uintmax_t bytes = 0;
  long dropped = 0, repeated = 0;
};

struct RecorderStatus {
  bool recording = false;
  double duration = 0;  // s of video so far (while recording)
  int width = 0, height = 0, fps = 0;
  bool full = false;  // max_seconds reached: frames are no longer taken
  std::string error;  // the last failure ("" if none)
  std::optional<FinishedRecording> last;
};

class SessionRecorder : public render::FrameSink {
 public:
  explicit SessionRecorder(SessionRecorderOptions options = {});
  ~SessionRecorder() override;  // cancels a running recording, removes its files
  SessionRecorder(const SessionRecorder&) = delete;
  SessionRecorder& operator=(const SessionRecorder&) = delete;

  // Starts ffmpeg for width × height frames. Throws RecorderBusy while a recording runs or is
  // being finished, VideoError when the folder cannot be written or ffmpeg cannot start.
  void start(int width, int height);
  // Finishes the MP4 and keeps it for download (in the temporary folder replacing the previous
  // one). Throws RecorderBusy
  // when nothing records, VideoError when the encoder failed (nothing is kept).
  FinishedRecording stop();
  RecorderStatus status() const;
  std::optional<FinishedRecording> last() const;
  // The folder the MP4s go to ("" until the first start).
  std::filesystem::path folder_in_use() const;

  bool wants_frames() const override;
  void take(const unsigned char* rgb, int width, int height, double sim_time) override;

 private:

  SessionRecorderOptions options_;
  mutable std::mutex mutex_;
  std::shared_ptr<LiveRecording> active_;  // shared: take() may hold it while stop() finishes it
  bool finishing_ = false;
  OutputFolder folder_;  // made on first use (mutex_ held)
  uint64_t count_ = 0;
  std::string error_;
  std::optional<FinishedRecording> last_;
};

}  // namespace set::video
