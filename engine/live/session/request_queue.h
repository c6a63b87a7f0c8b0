#pragma once
// The requests other threads give a live session, numbered 1, 2, ... in the order given, and how
// far the sim thread has applied them (a request counts as applied with every earlier one). The
// sim thread also waits here between ticks: for a request, stop() or its pacing's deadline.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

#include "engine/live/session/wall_clock.h"

namespace set::session {

template <typename T>
class RequestQueue {
 public:
  struct Queued {
    uint64_t id = 0;
    T request;
  };

  // Queues the request and wakes the sim thread; returns its id.
  uint64_t submit(T request) {
    uint64_t id;
    {
      std::lock_guard lock(mutex_);
      id = ++next_id_;
      queue_.push_back({id, std::move(request)});
    }
    queued_cv_.notify_all();
    return id;
  }
  std::optional<Queued> pop() {
    std::lock_guard lock(mutex_);
    if (queue_.empty()) return std::nullopt;
    Queued q = std::move(queue_.front());
    queue_.pop_front();
    return q;
  }
  // Request id (and every earlier one) is applied; wait_applied() waiters wake at notify_applied().
  void mark_applied(uint64_t id) {
    std::lock_guard lock(mutex_);
    applied_id_ = std::max(applied_id_, id);
  }
  void notify_applied() const { applied_cv_.notify_all(); }
  uint64_t applied() const {
    std::lock_guard lock(mutex_);
    return applied_id_;
  }
  // True once request id is applied; false at the timeout or stop().
  bool wait_applied(uint64_t id, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    return applied_cv_.wait_for(lock, timeout, [&] { return applied_id_ >= id || stopping_; }) && applied_id_ >= id;
  }

  // Blocks until a request is queued or stop(), or until deadline on clock.
  void wait_until(WallClock& clock, WallClock::time_point deadline) {
    std::unique_lock lock(mutex_);
    clock.wait_until(lock, queued_cv_, deadline, [&] { return !queue_.empty() || stopping_.load(); });
  }
  // Blocks until a request is queued or stop(), or for timeout of real time.
  void wait_for(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    queued_cv_.wait_for(lock, timeout, [&] { return !queue_.empty() || stopping_; });
  }

  void stop() {
    {
      std::lock_guard lock(mutex_);  // a waiter checks stopping under this lock: no lost wake-up
      stopping_ = true;
    }
    queued_cv_.notify_all();
  }
  void restart() { stopping_ = false; }  // before the sim thread starts again
  bool stopping() const { return stopping_; }

 private:
  mutable std::mutex mutex_;
  std::condition_variable queued_cv_;
  mutable std::condition_variable applied_cv_;
  std::deque<Queued> queue_;
  uint64_t next_id_ = 0, applied_id_ = 0;
  std::atomic<bool> stopping_{false};
};

}  // namespace set::session
