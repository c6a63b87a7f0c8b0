#include "engine/live/video/live_recording.h"

#include <algorithm>
#include <cmath>

namespace set::video {

LiveRecording::LiveRecording(const std::filesystem::path& out, int width, int height, LiveRecordingOptions options)
    : options_(std::move(options)), width_(width), height_(height) {
  if (options_.max_seconds <= 0 || options_.max_gap < 0 || options_.queue_frames < 1)
    throw VideoError("live recording: max_seconds must be > 0, max_gap >= 0, queue_frames >= 1");
  const Mp4Options mp4{.width = width, .height = height, .fps = options_.fps,
                       .ffmpeg = options_.ffmpeg, .preset = options_.preset, .crf = options_.crf};
  writer_ = std::make_unique<Mp4Writer>(out, mp4);  // checks size, fps and path; starts ffmpeg
  worker_ = std::thread([this] { run(); });
}

LiveRecording::~LiveRecording() { cancel(); }

bool LiveRecording::push(const unsigned char* rgb, double sim_time) {
  std::lock_guard lock(mutex_);
  if (stopping_ || stopped_ || !error_.empty()) return false;
  ++pushed_;
  const double fps = options_.fps;
  // A long jump is measured from the previous frame offered, dropped or not: frames dropped while
  // the encoder was behind leave a gap that is filled, not a new stretch.
  const double previous_offered = started_ ? offered_t_ : sim_time;
  offered_t_ = sim_time;
  if (!started_) {
    started_ = true;
    t0_ = last_t_ = sim_time;
  } else if (sim_time < last_t_ - 0.5 / fps) {
    t0_ = sim_time - next_slot_ / fps;  // time went back (a reset): go on right after the last frame
  }
  long slot = std::lround((sim_time - t0_) * fps);
  if (slot < next_slot_) {  // a slot already written: this frame is not needed
    ++dropped_;
    last_t_ = std::max(last_t_, sim_time);
    return true;
  }
  long gap = slot - next_slot_;
  if (sim_time - previous_offered > options_.max_gap) {  // a long jump: do not fill it, start a new stretch
    t0_ = sim_time - next_slot_ / fps;
    slot = next_slot_;
    gap = 0;
  }
  if (slot >= std::lround(options_.max_seconds * fps)) {
    ++dropped_;
    return false;
  }
  if (queue_.size() >= options_.queue_frames) {  // the encoder is behind: drop, a later frame fills in
    ++dropped_;
    return true;
  }
  Item item;
  item.rgb.assign(rgb, rgb + static_cast<size_t>(width_) * height_ * 3);
  item.repeat_before = next_slot_ == 0 ? 0 : gap;
  repeated_ += item.repeat_before;
  queue_.push_back(std::move(item));
  next_slot_ = slot + 1;
  last_t_ = sim_time;
  cv_.notify_all();
  return true;
}

void LiveRecording::run() {
  std::vector<unsigned char> previous;
  while (true) {
    Item item;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return !queue_.empty() || stopping_; });
      if (queue_.empty()) return;  // stopping and drained
      item = std::move(queue_.front());
      queue_.pop_front();
    }
    try {
      for (long r = 0; r < item.repeat_before && !previous.empty(); ++r) writer_->write_frame(previous.data());
      writer_->write_frame(item.rgb.data());
      previous = std::move(item.rgb);
      std::lock_guard lock(mutex_);
      written_ = writer_->frames();
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex_);
      error_ = e.what();
      queue_.clear();
      return;
    }
  }
}

LiveRecordingSummary LiveRecording::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopped_) throw VideoError("live recording: already stopped");
    stopping_ = true;
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
  std::string error;
  LiveRecordingSummary s;
  {
    std::lock_guard lock(mutex_);
    stopped_ = true;
    error = error_;
    s.pushed = pushed_, s.dropped = dropped_, s.repeated = repeated_;
  }
  if (!error.empty()) {
    writer_->abort();
    throw VideoError("live recording failed: " + error);
  }
  writer_->finish();  // throws (file removed) when nothing was written
  s.file = writer_->target();
  s.frames = writer_->frames();
  s.duration = static_cast<double>(s.frames) / options_.fps;
  return s;
}

void LiveRecording::cancel() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
  std::lock_guard lock(mutex_);
  if (!stopped_ && writer_) writer_->abort();
  stopped_ = true;
}

bool LiveRecording::active() const {
  std::lock_guard lock(mutex_);
  return !stopping_ && !stopped_ && error_.empty();
}

double LiveRecording::duration() const {
  std::lock_guard lock(mutex_);
  return static_cast<double>(next_slot_) / options_.fps;
}

std::string LiveRecording::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

}  // namespace set::video
