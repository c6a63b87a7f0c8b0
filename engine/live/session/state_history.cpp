#include "engine/live/session/state_history.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace set::session {

StateHistory::StateHistory(int nq, double fps, double seconds) : nq_(nq), fps_(fps) {
  if (nq < 1) throw std::invalid_argument("state history: nq must be positive, got " + std::to_string(nq));
  if (!(fps > 0) || !(seconds > 0)) throw std::invalid_argument("state history: fps and seconds must be positive");
  const auto frames = static_cast<size_t>(std::max(1L, std::lround(fps * seconds)));
  ring_.resize(frames);
  for (auto& f : ring_) f.qpos.assign(static_cast<size_t>(nq), 0.0);
}

void StateHistory::record(const HistoryFrame& frame) {
  std::lock_guard lock(mutex_);
  // Vector assignment reuses the slot's storage of nq values: nothing is allocated here.
  ring_[next_] = frame;
  next_ = (next_ + 1) % ring_.size();
  count_ = std::min(count_ + 1, ring_.size());
}

void StateHistory::clear() {
  std::lock_guard lock(mutex_);
  next_ = 0;
  count_ = 0;
}

size_t StateHistory::size() const {
  std::lock_guard lock(mutex_);
  return count_;
}

size_t StateHistory::last(double seconds, std::vector<HistoryFrame>& out) const {
  std::lock_guard lock(mutex_);
  const long wanted = std::isfinite(seconds) && seconds > 0 ? std::lround(seconds * fps_) : 0;
  const size_t n = std::min(static_cast<size_t>(wanted), count_);
  out.resize(n);
  const size_t first = (next_ + ring_.size() - n) % ring_.size();  // oldest of the n newest
  for (size_t i = 0; i < n; ++i) out[i] = ring_[(first + i) % ring_.size()];
  return n;
}

}  // namespace set::session
