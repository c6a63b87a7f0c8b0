#pragma once
// The fork of a live session: the episode replayed from its seed and its events before a tick of
// the history, as fast as the machine goes, its replayed pose and truth compared bit for bit with
// the entry recorded at that tick, then live. The sim thread runs the replay (Session); this
// holds the fork under way and its progress, which any thread reads.
#include <chrono>
#include <mutex>
#include <optional>
#include <string>

#include "engine/live/session/state_history.h"
#include "engine/scenario/scenario.h"

namespace set::session {

// A fork as clients see it.
struct ForkProgress {
  bool active = false;      // replaying now
  bool finished = false;    // the last fork reached its tick
  double until = -1;        // s, scenario time of the tick forked from
  double replayed = 0;      // s of sim time replayed so far
  double wall_seconds = 0;  // wall time the replay took (so far)
  bool identical = false;   // finished: the replayed pose and truth equal the recorded ones bit for bit
  std::string driver;       // the estimator driving after the fork
};

// A fork as asked for.
struct ForkRequest {
  Scenario replay;        // the episode's start and its events before `until`
  double until = 0;       // s, scenario time of the tick forked from
  uint64_t episode = 0;   // the episode it forks (dropped if a reset came first)
  std::string estimator;  // driving after the fork ("": unchanged)
  HistoryFrame expected;  // the recorded entry at `until`
};

class ForkReplay {
 public:
  // Sim thread: the fork's replay begins (its episode was just started from fork.replay).
  void begin(const ForkRequest& fork);
  bool replaying() const { return fork_.has_value(); }  // sim thread
  double seconds() const;                               // wall seconds since begin()
  void abandon();                                       // the replay cannot reach its tick (the sim diverged): no fork
  // After a tick of the replay at scenario time t, wall seconds into it: true while t is short of
  // the fork's tick (the progress then says how far it got).
  bool short_of(double t, double wall);
  // At the fork's tick: the replay ends; returns the fork, and in identical whether the replayed
  // pose (qpos, the model's nq values) and truth equal the recorded ones bit for bit.
  ForkRequest reach(const double* qpos, const Privileged& truth, bool& identical);
  // The fork runs live with driver: its progress says so; returns the notice that reports it.
  std::string finished(const ForkRequest& fork, double t, double wall, bool identical, const std::string& driver);

  ForkProgress progress() const;  // any thread

 private:
  std::optional<ForkRequest> fork_;  // the fork replaying now
  std::chrono::steady_clock::time_point started_;
  mutable std::mutex mutex_;
  ForkProgress progress_;
};

}  // namespace set::session
