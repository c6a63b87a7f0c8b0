#pragma once
// The last 60 s of the live session, one entry per estimator tick: what the dashboard's review
// shows at any of those ticks (the pose to re-render, the truth and every estimate, the FSM state,
// the skill phase, the attention) and what "save the last seconds" renders into an MP4. The sim
// thread records; the review, the timeline and the saver copy entries out. A ring preallocated
// at construction: each slot is a copy of the shape frame, so record() copies into a slot and
// never allocates (a short lock and a copy of about 1 to 4 KB per estimator tick).
#include <array>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "engine/policy/command.h"
#include "engine/policy/fsm_state.h"
#include "estimator/attention.h"
#include "estimator/types.h"

namespace set::session {

// What happened at an entry's tick, for the timeline's markers (bits of HistoryFrame::marks).
enum HistoryMark : uint8_t {
  kMarkSkill = 1,      // a skill was requested
  kMarkPush = 2,       // a push was applied
  kMarkEstimator = 4,  // the driving estimator was switched
  kMarkFall = 8,       // the reset policy triggered: the robot fell
  kMarkReport = 16,    // the policy reported what became of a skill (landed, failed, dropped)
};

struct HistoryFrame {
  double time = 0;           // s, scenario time (since the episode began) of this estimator tick
  uint64_t episode = 0;      // the session's episode count (increments at each reset)
  std::vector<double> qpos;  // nq values
  Privileged truth;
  std::vector<Privileged> estimates;  // one per estimator of the session, in its order
  int driver = 0;                     // index into the session's estimator_names()
  StateId state = StateId::Passive;
  std::array<char, 24> skill_phase{};  // Policy::skill_phase(), "" outside a skill
  Command command;
  int reset_triggers = 0;
  std::array<char, 64> event{};  // the latest request applied ("push 0.8 m/s"), "" if none
  double event_time = -1;        // s, scenario time of that request
  uint8_t marks = 0;             // HistoryMark bits of what happened since the previous entry
  std::array<char, 96> mark_text{};  // what they were ("jump requested", "fell", the skill's report)
  // The attention of the attending estimator the dashboard watches (attention_estimator < 0: none).
  int attention_estimator = -1;
  AttentionSnapshot attention;

  const Privileged& driver_estimate() const { return estimates[static_cast<size_t>(driver)]; }
};

// One timeline marker: an entry with marks.
struct HistoryMarker {
  double time = 0;  // s, scenario time
  uint8_t marks = 0;
  std::string text;
};

// The entries of one episode in the ring: their times and count.
struct HistorySpan {
  double from = 0, to = 0;  // s, scenario times of the oldest and newest entry
  size_t count = 0;         // 0: none of this episode in the ring
};

class StateHistory {
 public:
  // Room for round(seconds × rate) entries shaped as `shape` (its qpos, estimates and attention
  // sizes), allocated now. rate: entries per second of sim time (the estimator rate).
  StateHistory(const HistoryFrame& shape, double rate, double seconds);

  // Sim thread: copies frame (shaped as the shape frame) over the oldest entry once full.
  void record(const HistoryFrame& frame);
  void clear();

  // The last min(round(seconds × rate), size()) entries, oldest first, every stride-th of them (the
  // newest kept), copied into out (its storage is reused). Returns how many.
  size_t last(double seconds, std::vector<HistoryFrame>& out, int stride = 1) const;

  HistorySpan span(uint64_t episode) const;
  // The entry of `episode` nearest to time t, moved `offset` entries (clamped at the episode's
  // first and last entry), copied into out. False when the ring holds no entry of the episode.
  bool nearest(uint64_t episode, double t, int offset, HistoryFrame& out) const;
  // The entries of `episode` with marks, oldest first.
  std::vector<HistoryMarker> markers(uint64_t episode) const;

  size_t size() const;
  size_t capacity() const { return ring_.size(); }
  double rate() const { return rate_; }
  double max_seconds() const { return static_cast<double>(ring_.size()) / rate_; }
  double buffered_seconds() const { return static_cast<double>(size()) / rate_; }
  size_t entry_bytes() const { return entry_bytes_; }  // heap and inline bytes of one entry
  int nq() const { return nq_; }

 private:
  const HistoryFrame& at(size_t age) const;  // age 0: the newest (under mutex_)
  size_t episode_count(uint64_t episode) const;

  int nq_;
  double rate_;
  size_t entry_bytes_ = 0;
  mutable std::mutex mutex_;
  std::vector<HistoryFrame> ring_;
  size_t next_ = 0;   // the slot record() fills next
  size_t count_ = 0;  // filled slots, ≤ capacity
};

}  // namespace set::session
