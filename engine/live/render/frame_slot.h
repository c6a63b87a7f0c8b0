#pragma once
// The latest rendered video frame, shared by every MJPEG viewer: encoded once, read by many.
// The render thread publishes; stream threads wait (with a timeout) for a newer one.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace set::render {

struct Frame {
  uint64_t seq = 0;       // 1, 2, ... per published frame
  double sim_time = 0;    // s, the sim time of the pose it shows
  uint64_t pose_seq = 0;  // the pose snapshot it was rendered from
  std::chrono::steady_clock::time_point rendered_at;
  int width = 0, height = 0;
  std::string camera;
  std::vector<unsigned char> jpeg;
};

class FrameSlot {
 public:
  void publish(std::shared_ptr<Frame> frame) {
    {
      std::lock_guard lock(mutex_);
      frame->seq = ++seq_;
      latest_ = std::move(frame);
    }
    cv_.notify_all();
  }
  std::shared_ptr<const Frame> latest() const {
    std::lock_guard lock(mutex_);
    return latest_;
  }
  // The latest frame if its seq is above after_seq, else waits up to timeout; nullptr if none came.
  std::shared_ptr<const Frame> wait_newer(uint64_t after_seq, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return woken_ || (latest_ && latest_->seq > after_seq); });
    if (latest_ && latest_->seq > after_seq) return latest_;
    return nullptr;
  }
  // Wakes every waiter at once (server shutdown); later waits return at their timeout as usual.
  void wake_all() {
    {
      std::lock_guard lock(mutex_);
      woken_ = true;
    }
    cv_.notify_all();
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::shared_ptr<const Frame> latest_;
  uint64_t seq_ = 0;
  bool woken_ = false;
};

}  // namespace set::render
