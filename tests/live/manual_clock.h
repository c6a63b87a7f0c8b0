#pragma once
// A wall clock that moves only when the test says so: the session paces against it, so a test
// sets how much wall time passes and then waits on the session's own conditions, never sleeps.
#include <atomic>

#include "engine/live/session/wall_clock.h"

namespace set::session::test {

class ManualClock : public WallClock {
 public:
  time_point now() const override { return time_point(std::chrono::nanoseconds(now_ns_.load())); }
  void wait_until(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, time_point deadline,
                  const std::function<bool()>& wake) override {
    {
      std::lock_guard guard(waiter_mutex_);
      waiter_ = {lock.mutex(), &cv};
    }
    cv.wait(lock, [&] { return wake() || now() >= deadline; });
  }
  // Moves the clock on and wakes the session's wait (under its mutex, so no wake-up is lost).
  void advance(std::chrono::nanoseconds step) {
    now_ns_ += step.count();
    std::pair<std::mutex*, std::condition_variable*> waiter;
    {
      std::lock_guard guard(waiter_mutex_);
      waiter = waiter_;
    }
    if (!waiter.first) return;
    std::lock_guard lock(*waiter.first);
    waiter.second->notify_all();
  }

 private:
  std::atomic<long long> now_ns_{1'000'000'000};
  std::mutex waiter_mutex_;
  std::pair<std::mutex*, std::condition_variable*> waiter_{nullptr, nullptr};
};

}  // namespace set::session::test
