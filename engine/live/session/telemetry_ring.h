#pragma once
// The live session's recent telemetry: one row per estimator tick, the newest `capacity` kept,
// numbered 1, 2, ... over the session's life. Written by the sim thread, read by any thread (the
// SSE stream, the CSV export, the dashboard's state).
#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

#include "engine/policy/command.h"
#include "engine/policy/fsm_state.h"
#include "estimator/types.h"

namespace set::session {

// One estimator tick as the session saw it (the episode's TelemetryRow plus live numbers).
struct TelemetrySample {
  uint64_t seq = 0;      // 1, 2, ... over the session's life (not reset by reset())
  uint64_t episode = 0;  // 0, 1, ...: increments at each reset
  double time = 0;       // s, sim time
  Privileged truth;
  std::vector<Privileged> estimates;  // one per estimator_names()
  std::vector<double> latency_us;     // each estimator's last update() wall time, µs
  int driver = 0;
  Command command;
  StateId state = StateId::Passive;
  std::array<bool, kNumLegs> contacts{};
  bool reset_triggered = false;  // the reset-policy trigger fired in this estimator period
  int reset_triggers = 0;        // since the episode began
  double real_time_factor = 0;   // sim seconds per wall second, over the last ~0.5 s
  uint64_t applied_request = 0;  // id of the last request applied before this row
};

class TelemetryRing {
 public:
  explicit TelemetryRing(size_t capacity) : capacity_(capacity) {}

  // Numbers the sample (seq), keeps it, drops the oldest beyond capacity, wakes waiters. Returns seq.
  uint64_t push(TelemetrySample sample);
  void clear();  // a new episode: the rows go, the numbering goes on
  // Rows with seq > after_seq, oldest first, at most max of the newest.
  std::vector<TelemetrySample> after(uint64_t after_seq, size_t max = SIZE_MAX) const;
  // Waits until a row with seq > after_seq exists, the timeout or stop(); returns the newest seq.
  uint64_t wait(uint64_t after_seq, std::chrono::milliseconds timeout) const;
  uint64_t last_seq() const;
  void stop();  // wakes every waiter; waits return at once from then on

 private:
  size_t capacity_;
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::deque<TelemetrySample> rows_;
  uint64_t seq_ = 0;
  bool stopped_ = false;
};

}  // namespace set::session
