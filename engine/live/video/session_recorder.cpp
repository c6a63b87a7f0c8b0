#include "engine/live/video/session_recorder.h"

#include <ctime>

#include "engine/live/video/output_folder.h"

namespace set::video {

SessionRecorder::SessionRecorder(SessionRecorderOptions options)
    : options_(std::move(options)), folder_(options_.dir, "set-inspector-recordings", "recording folder", "recordings") {}

SessionRecorder::~SessionRecorder() {
  std::shared_ptr<LiveRecording> active;
  {
    std::lock_guard lock(mutex_);
    active = std::move(active_);
  }
  if (active) active->cancel();
}

void SessionRecorder::start(int width, int height) {
  std::lock_guard lock(mutex_);
  if (active_) throw RecorderBusy("already recording: stop the current recording first");
  if (finishing_) throw RecorderBusy("the previous recording is still being finished: try again in a moment");
  try {
    const std::filesystem::path file = folder_.stamped_mp4("recording", count_ + 1);  // named by the start
    active_ = std::make_shared<LiveRecording>(file, width, height, options_.live);  // starts ffmpeg
    error_.clear();
  } catch (const VideoError& e) {
    error_ = e.what();
    throw;
  }
}

FinishedRecording SessionRecorder::stop() {
  std::shared_ptr<LiveRecording> active;
  {
    std::lock_guard lock(mutex_);
    if (!active_) throw RecorderBusy(finishing_ ? "the recording is already being finished" : "not recording");
    active = std::move(active_);
    finishing_ = true;
  }
  // Finishing waits for ffmpeg (up to a second or two): outside the lock, so frames and status go on.
  FinishedRecording done;
  try {
    LiveRecordingSummary s = active->stop();
    done.file = s.file;
    done.frames = s.frames;
    done.duration = s.duration;
    done.dropped = s.dropped;
    done.repeated = s.repeated;
    std::error_code ec;
    done.bytes = std::filesystem::file_size(s.file, ec);
  } catch (const VideoError& e) {
    std::lock_guard lock(mutex_);
    finishing_ = false;
    error_ = e.what();
    throw;
  }
  std::lock_guard lock(mutex_);
  finishing_ = false;
  done.number = ++count_;
  std::error_code ec;
  if (folder_.owned() && last_ && last_->file != done.file) std::filesystem::remove(last_->file, ec);  // temporary: keep one
  last_ = done;
  return done;
}

RecorderStatus SessionRecorder::status() const {
  std::lock_guard lock(mutex_);
  RecorderStatus s;
  s.last = last_;
  s.error = error_;
  if (active_) {
    s.recording = true;
    s.duration = active_->duration();
    s.width = active_->width(), s.height = active_->height(), s.fps = active_->fps();
    s.full = s.duration >= options_.live.max_seconds - 0.5 / s.fps;
    if (s.error.empty()) s.error = active_->error();
  }
  return s;
}

std::optional<FinishedRecording> SessionRecorder::last() const {
  std::lock_guard lock(mutex_);
  return last_;
}

std::filesystem::path SessionRecorder::folder_in_use() const {
  std::lock_guard lock(mutex_);
  return folder_.made();
}

bool SessionRecorder::wants_frames() const {
  std::lock_guard lock(mutex_);
  return active_ && active_->active();
}

void SessionRecorder::take(const unsigned char* rgb, int width, int height, double sim_time) {
  std::shared_ptr<LiveRecording> active;
  {
    std::lock_guard lock(mutex_);
    active = active_;
  }
  if (!active || width != active->width() || height != active->height()) return;
  active->push(rgb, sim_time);  // copies into its queue; false once full or failed (status says so)
}

}  // namespace set::video
