#include "engine/live/session/state_history.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace set::session {

StateHistory::StateHistory(const HistoryFrame& shape, double rate, double seconds)
    : nq_(static_cast<int>(shape.qpos.size())), rate_(rate) {
  if (nq_ < 1) throw std::invalid_argument("state history: the shape frame needs its nq joint positions");
  if (!(rate > 0) || !(seconds > 0)) throw std::invalid_argument("state history: rate and seconds must be positive");
  const auto entries = static_cast<size_t>(std::max(1L, std::lround(rate * seconds)));
  ring_.assign(entries, shape);
  entry_bytes_ = sizeof(HistoryFrame) + shape.qpos.size() * sizeof(double) +
                 shape.estimates.size() * sizeof(Privileged) + shape.attention.weights.size() * sizeof(float);
}

void StateHistory::record(const HistoryFrame& frame) {
  std::lock_guard lock(mutex_);
  // Vector assignment reuses the slot's storage (shaped as the frame): nothing is allocated here.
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

const HistoryFrame& StateHistory::at(size_t age) const {
  return ring_[(next_ + ring_.size() - 1 - age) % ring_.size()];
}

size_t StateHistory::last(double seconds, std::vector<HistoryFrame>& out, int stride) const {
  std::lock_guard lock(mutex_);
  const long wanted = std::isfinite(seconds) && seconds > 0 ? std::lround(seconds * rate_) : 0;
  const size_t n = std::min(static_cast<size_t>(wanted), count_), step = static_cast<size_t>(std::max(1, stride));
  const size_t kept = (n + step - 1) / step;  // ages 0, step, 2 step, ... below n
  out.resize(kept);
  for (size_t i = 0; i < kept; ++i) out[i] = at((kept - 1 - i) * step);
  return kept;
}

// An episode's entries are the newest ones, since episodes only count up.
size_t StateHistory::episode_count(uint64_t episode) const {
  size_t n = 0;
  while (n < count_ && at(n).episode == episode) ++n;
  return n;
}

HistorySpan StateHistory::span(uint64_t episode) const {
  std::lock_guard lock(mutex_);
  const size_t n = episode_count(episode);
  if (n == 0) return {};
  return {at(n - 1).time, at(0).time, n};
}

bool StateHistory::nearest(uint64_t episode, double t, int offset, HistoryFrame& out) const {
  std::lock_guard lock(mutex_);
  const size_t n = episode_count(episode);
  if (n == 0) return false;
  // Ages n-1 (oldest) .. 0 (newest) in time order; binary search by time over index i = n-1-age.
  auto time_of = [&](size_t i) { return at(n - 1 - i).time; };
  size_t lo = 0, hi = n - 1;
  while (lo < hi) {
    const size_t mid = (lo + hi) / 2;
    if (time_of(mid) < t)
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo > 0 && t - time_of(lo - 1) <= time_of(lo) - t) --lo;  // the nearer of the two around t
  const long moved = std::clamp(static_cast<long>(lo) + offset, 0L, static_cast<long>(n) - 1);
  out = at(n - 1 - static_cast<size_t>(moved));
  return true;
}

std::vector<HistoryMarker> StateHistory::markers(uint64_t episode) const {
  std::lock_guard lock(mutex_);
  std::vector<HistoryMarker> out;
  for (size_t age = episode_count(episode); age-- > 0;) {
    const HistoryFrame& f = at(age);
    if (f.marks != 0) out.push_back({f.time, f.marks, f.mark_text.data()});
  }
  return out;
}

}  // namespace set::session
