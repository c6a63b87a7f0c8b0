#include "engine/live/session/published_state.h"

namespace set::session {

void PublishedState::publish_status(SessionStatus status) {
  std::lock_guard lock(mutex_);
  status.pose_seq = pose_.seq;
  status_ = std::move(status);
}

void PublishedState::review(const HistoryFrame& entry) {
  {
    std::lock_guard lock(mutex_);
    review_ = entry;
    ++pose_.seq;
    status_.pose_seq = pose_.seq;
  }
  pose_cv_.notify_all();
}

bool PublishedState::leave_review() {
  std::lock_guard lock(mutex_);
  if (!review_) return false;
  review_.reset();
  return true;
}

SessionStatus PublishedState::status() const {
  std::lock_guard lock(mutex_);
  SessionStatus s = status_;
  s.reviewing = review_.has_value();
  s.review_time = review_ ? review_->time : -1;
  return s;
}

PoseSnapshot PublishedState::pose() const {
  std::lock_guard lock(mutex_);
  if (!review_) return pose_;
  return {pose_.seq, review_->time, review_->time, true, review_->state, review_->qpos};
}

std::optional<HistoryFrame> PublishedState::reviewed() const {
  std::lock_guard lock(mutex_);
  return review_;
}

bool PublishedState::has_published() const {
  std::lock_guard lock(mutex_);
  return status_.last_sample > 0 || pose_.seq > 0;
}

uint64_t PublishedState::wait_pose(uint64_t after_seq, std::chrono::milliseconds timeout,
                                   const std::function<bool()>& stopping) const {
  std::unique_lock lock(mutex_);
  pose_cv_.wait_for(lock, timeout, [&] { return pose_.seq > after_seq || stopping(); });
  return pose_.seq;
}

}  // namespace set::session
