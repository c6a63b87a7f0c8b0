#include "engine/live/session/pacing.h"

#include <algorithm>

namespace set::session {

namespace {

double seconds_between(WallClock::time_point a, WallClock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

Pacing::Pacing(std::shared_ptr<WallClock> clock, double speed)
    : clock_(clock ? std::move(clock) : std::make_shared<SteadyWallClock>()), speed_(speed) {}

void Pacing::anchor(double sim_time) {
  anchor_wall_ = clock_->now();
  anchor_sim_ = sim_time;
}

void Pacing::restart(double sim_time) {
  anchor(sim_time);
  window_wall_ = anchor_wall_;
  window_sim_ = anchor_sim_;
}

void Pacing::run_from(double sim_time) {
  paused_ = false;
  restart(sim_time);
}

void Pacing::pause() {
  paused_ = true;
  rtf_ = 0;
}

void Pacing::resume(double sim_time) {
  if (paused_) restart(sim_time);
  paused_ = false;
}

void Pacing::set_speed(double speed, double sim_time) {
  speed_ = speed;
  anchor(sim_time);
}

std::optional<WallClock::time_point> Pacing::wait_for_tick(double sim_time) {
  const double wall = seconds_between(anchor_wall_, clock_->now());
  const double due = (sim_time - anchor_sim_) / speed_;  // wall time the tick is due
  if (due > wall)
    return anchor_wall_ +
           std::chrono::duration_cast<WallClock::time_point::duration>(std::chrono::duration<double>(due));
  if (wall - due > 0.1) anchor(sim_time);  // a slow machine, a debugger
  return std::nullopt;
}

void Pacing::ticked(double sim_time) {
  const auto now = clock_->now();
  const double window = seconds_between(window_wall_, now);
  if (window >= 0.5) {
    rtf_ = std::max(0.0, sim_time - window_sim_) / window;
    window_wall_ = now, window_sim_ = sim_time;
  }
}

}  // namespace set::session
