#pragma once
// The last seconds of the live session, one entry per video frame of sim time, for the dashboard's
// "save the last 20 s": the sim thread records what a re-render needs (the pose and what the
// overlay shows), a render thread copies the entries out and renders them into an MP4 while the
// sim runs on. A ring preallocated at construction: record() copies into a slot and never
// allocates, so the sim thread pays a short lock and a copy of about 300 bytes per video frame.
#include <array>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include "engine/policy/command.h"
#include "engine/policy/fsm_state.h"
#include "estimator/types.h"

namespace set::session {

struct HistoryFrame {
  double time = 0;           // s, scenario time (since the episode began)
  uint64_t episode = 0;      // the session's episode count (increments at each reset)
  std::vector<double> qpos;  // nq values
  // The latest estimator tick of this episode (row_time < 0: none yet): the overlay's plots.
  double row_time = -1;        // s, scenario time
  Privileged truth, estimate;  // estimate: the driving estimator's
  int driver = 0;              // index into the session's estimator_names()
  StateId state = StateId::Passive;
  std::array<char, 24> skill_phase{};  // Policy::skill_phase(), "" outside a skill
  Command command;
  int reset_triggers = 0;
  std::array<char, 64> event{};  // the latest request applied ("push 0.8 m/s"), "" if none
  double event_time = -1;        // s, scenario time of that request
};

class StateHistory {
 public:
  // Room for seconds × fps frames of nq joint positions each, allocated now.
  StateHistory(int nq, double fps = 30, double seconds = 20);

  // Sim thread: copies frame (frame.qpos must hold nq values) over the oldest entry once full.
  void record(const HistoryFrame& frame);
  void clear();

  // The last min(round(seconds × fps), size()) frames, oldest first, copied into out (its storage
  // is reused). Returns how many.
  size_t last(double seconds, std::vector<HistoryFrame>& out) const;

  size_t size() const;
  size_t capacity() const { return ring_.size(); }
  double fps() const { return fps_; }
  double max_seconds() const { return static_cast<double>(ring_.size()) / fps_; }
  double buffered_seconds() const { return static_cast<double>(size()) / fps_; }
  int nq() const { return nq_; }

 private:
  int nq_;
  double fps_;
  mutable std::mutex mutex_;
  std::vector<HistoryFrame> ring_;
  size_t next_ = 0;   // the slot record() fills next
  size_t count_ = 0;  // filled slots, ≤ capacity
};

}  // namespace set::session
