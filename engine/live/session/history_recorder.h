#pragma once
// What the live session writes into its state history (state_history.h): one entry per estimator
// tick, filled in place from the episode, with what happened since the previous entry (the
// timeline's marks) and the latest request applied (the saved clips' overlay). Sim thread; the
// history itself is read by any thread.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "engine/live/session/state_history.h"
#include "engine/robot/episode.h"

namespace set::session {

class HistoryRecorder {
 public:
  // Entries of nq qpos values, `estimators` estimates and room for attention_floats attention
  // weights; rate: entries per second of sim time; seconds: how much the history keeps.
  HistoryRecorder(size_t nq, size_t estimators, size_t attention_floats, double rate, double seconds);

  const StateHistory& history() const { return *history_; }
  void new_episode();  // no marks, no latest request
  // For the next entry: kind's bit, and text after those of earlier marks ("; " between).
  void mark(HistoryMark kind, const std::string& text);
  // The latest request applied ("push 1.5 m/s left") at scenario time t (s).
  void event(double t, const std::string& text);
  // The entry of the episode's estimator tick that just ran: scenario time from start_time (the
  // sim time the episode began), its number, and the attention of the watched estimator (index
  // < 0 or null: none). The marks go with it.
  void record(const Episode& episode, double start_time, uint64_t number, int attention_estimator,
              const AttentionSnapshot* attention);

 private:
  std::unique_ptr<StateHistory> history_;
  HistoryFrame frame_;         // filled in place each estimator tick (sized once)
  uint8_t pending_marks_ = 0;  // HistoryMark bits for the next entry
  std::array<char, 96> pending_mark_text_{};
  std::array<char, 64> last_event_{};  // the latest request applied
  double last_event_time_ = -1;
};

}  // namespace set::session
