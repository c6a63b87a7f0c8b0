#pragma once
// Real-time pacing of the live session's sim: sim time advances `speed` seconds per second of the
// wall clock (wall_clock.h) from an anchor, and the real-time factor is measured over windows of
// at least 0.5 s of wall time. Paused, no tick is due and the status's factor reads 0. The sim
// thread's alone.
#include <memory>
#include <optional>

#include "engine/live/session/wall_clock.h"

namespace set::session {

class Pacing {
 public:
  // clock: what sim time is paced against; null: the steady clock.
  Pacing(std::shared_ptr<WallClock> clock, double speed);

  WallClock& clock() const { return *clock_; }
  bool paused() const { return paused_; }
  double speed() const { return speed_; }
  // Sim seconds per wall second over the latest window (ticks while paused, stepping, update it too).
  double real_time_factor() const { return rtf_; }
  // What the status shows: the factor, 0 while paused.
  double shown_real_time_factor() const { return paused_ ? 0 : rtf_; }

  // Anchors the pacing and the factor's window at sim_time, now: a new episode, a resume, the
  // fork going live.
  void restart(double sim_time);
  // Unpaused from sim_time on, anchored anew (the fork going live).
  void run_from(double sim_time);
  void pause();                                   // the factor reads 0 until it is measured again
  void resume(double sim_time);                   // anchored anew at sim_time when it was paused
  void set_speed(double speed, double sim_time);  // from sim_time on
  // When the tick that starts at sim_time is due: nullopt when it is due now (then, more than
  // 0.1 s behind, the pacing runs on from here rather than in a burst), else the wall time to
  // wait for.
  std::optional<WallClock::time_point> wait_for_tick(double sim_time);
  void ticked(double sim_time);  // after a tick: the factor, once its window is 0.5 s long

 private:
  void anchor(double sim_time);

  std::shared_ptr<WallClock> clock_;
  bool paused_ = false;
  double speed_ = 1;
  WallClock::time_point anchor_wall_, window_wall_;  // the pacing's anchor; the factor's window start
  double anchor_sim_ = 0, window_sim_ = 0, rtf_ = 0;
};

}  // namespace set::session
