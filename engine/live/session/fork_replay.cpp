#include "engine/live/session/fork_replay.h"

#include <algorithm>
#include <cstdio>

namespace set::session {

void ForkReplay::begin(const ForkRequest& fork) {
  fork_ = fork;
  started_ = std::chrono::steady_clock::now();
  std::lock_guard lock(mutex_);
  progress_ = ForkProgress{.active = true, .until = fork.until, .driver = fork.estimator};
}

double ForkReplay::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

void ForkReplay::abandon() {
  fork_.reset();
  std::lock_guard lock(mutex_);
  progress_.active = false;
}

bool ForkReplay::short_of(double t, double wall) {
  if (!(t < fork_->until - 1e-9)) return false;
  std::lock_guard lock(mutex_);
  progress_.replayed = t;
  progress_.wall_seconds = wall;
  return true;
}

ForkRequest ForkReplay::reach(const double* qpos, const Privileged& truth, bool& identical) {
  const HistoryFrame& want = fork_->expected;
  identical = std::equal(want.qpos.begin(), want.qpos.end(), qpos) && truth.as_array() == want.truth.as_array();
  ForkRequest done = std::move(*fork_);
  fork_.reset();
  return done;
}

std::string ForkReplay::finished(const ForkRequest& fork, double t, double wall, bool identical,
                                 const std::string& driver) {
  {
    std::lock_guard lock(mutex_);
    progress_ = ForkProgress{.finished = true,
                             .until = fork.until,
                             .replayed = t,
                             .wall_seconds = wall,
                             .identical = identical,
                             .driver = driver};
  }
  char text[160];
  std::snprintf(text, sizeof text, "forked at t %.2f s: replayed in %.1f s (%.0fx real time), %s; %s drives", t, wall,
                wall > 0 ? t / wall : 0.0, identical ? "the state equals the original's" : "THE STATE DIFFERS",
                driver.c_str());
  return text;
}

ForkProgress ForkReplay::progress() const {
  std::lock_guard lock(mutex_);
  return progress_;
}

}  // namespace set::session
