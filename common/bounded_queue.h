#pragma once
// A bounded hand-over between a producer and a consumer thread, so one stage of a pipeline runs
// at most `capacity` items ahead of the next. Either side may stop the other with an error.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <mutex>

namespace set {

template <class T>
class BoundedQueue {
 public:
  explicit BoundedQueue(size_t capacity) : capacity_(capacity) {}

  // Waits for room; false once the consumer closed the queue.
  bool push(T item) {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return queue_.size() < capacity_ || closed_; });
    if (closed_) return false;
    queue_.push_back(std::move(item));
    cv_.notify_all();
    return true;
  }
  // Waits for an item; false when the producer finished and the queue is empty, or it was closed.
  bool pop(T& item) {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return !queue_.empty() || finished_ || closed_; });
    if (closed_ || queue_.empty()) return false;
    item = std::move(queue_.front());
    queue_.pop_front();
    cv_.notify_all();
    return true;
  }
  // The producer is done (or failed with `error`).
  void finish(std::exception_ptr error = nullptr) {
    std::lock_guard lock(mutex_);
    finished_ = true;
    if (error && !error_) error_ = error;
    cv_.notify_all();
  }
  // The consumer gives up (or failed with `error`).
  void close(std::exception_ptr error = nullptr) {
    std::lock_guard lock(mutex_);
    closed_ = true;
    if (error && !error_) error_ = error;
    cv_.notify_all();
  }
  // The first error either side reported, or null.
  std::exception_ptr error() {
    std::lock_guard lock(mutex_);
    return error_;
  }

 private:
  size_t capacity_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<T> queue_;
  bool finished_ = false, closed_ = false;
  std::exception_ptr error_;
};

}  // namespace set
