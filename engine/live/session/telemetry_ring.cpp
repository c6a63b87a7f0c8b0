#include "engine/live/session/telemetry_ring.h"

namespace set::session {

uint64_t TelemetryRing::push(TelemetrySample sample) {
  uint64_t seq;
  {
    std::lock_guard lock(mutex_);
    sample.seq = seq = ++seq_;
    rows_.push_back(std::move(sample));
    while (rows_.size() > capacity_) rows_.pop_front();
  }
  cv_.notify_all();
  return seq;
}

void TelemetryRing::clear() {
  std::lock_guard lock(mutex_);
  rows_.clear();
}

std::vector<TelemetrySample> TelemetryRing::after(uint64_t after_seq, size_t max) const {
  std::lock_guard lock(mutex_);
  std::vector<TelemetrySample> out;
  if (rows_.empty() || rows_.back().seq <= after_seq) return out;
  // Rows are contiguous in seq, so the first wanted one is found by arithmetic.
  const uint64_t first_seq = rows_.front().seq;
  size_t begin = after_seq >= first_seq ? static_cast<size_t>(after_seq - first_seq + 1) : 0;
  if (rows_.size() - begin > max) begin = rows_.size() - max;
  out.assign(rows_.begin() + static_cast<std::ptrdiff_t>(begin), rows_.end());
  return out;
}

uint64_t TelemetryRing::wait(uint64_t after_seq, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  cv_.wait_for(lock, timeout, [&] { return seq_ > after_seq || stopped_; });
  return seq_;
}

uint64_t TelemetryRing::last_seq() const {
  std::lock_guard lock(mutex_);
  return seq_;
}

void TelemetryRing::stop() {
  {
    std::lock_guard lock(mutex_);
    stopped_ = true;
  }
  cv_.notify_all();
}

}  // namespace set::session
