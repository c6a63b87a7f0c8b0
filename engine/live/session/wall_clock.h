#pragma once
// The wall clock a live session paces sim time against, injectable so that tests drive time
// themselves (tests/live/manual_clock.h) instead of sleeping.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>

namespace set::session {

class WallClock {
 public:
  using time_point = std::chrono::steady_clock::time_point;
  virtual ~WallClock() = default;
  virtual time_point now() const = 0;
  // Blocks until now() >= deadline or wake() holds (or spuriously: callers loop). `lock` holds
  // the mutex that guards what wake() reads; `cv` is notified under it when that changes.
  virtual void wait_until(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, time_point deadline,
                          const std::function<bool()>& wake) = 0;
};

// The machine's steady clock: real time.
class SteadyWallClock : public WallClock {
 public:
  time_point now() const override { return std::chrono::steady_clock::now(); }
  void wait_until(std::unique_lock<std::mutex>& lock, std::condition_variable& cv, time_point deadline,
                  const std::function<bool()>& wake) override {
    cv.wait_until(lock, deadline, wake);
  }
};

}  // namespace set::session
