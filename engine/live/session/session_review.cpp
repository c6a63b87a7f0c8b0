// Time travel in the live session: the review of a stored tick of the history (the sim paused,
// pose() and attention() answering that tick) and the fork, which replays the episode from its
// seed and the events before a tick, unpaced, checks the replayed state against the recorded one
// bit for bit and goes on live from there.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/text.h"
#include "engine/live/session/session.h"

namespace set::session {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

// A time within half a tick of this episode's entries (nullopt: any, once there is one).
void Session::check_in_history(std::optional<double> t, const HistorySpan& span) const {
  if (span.count == 0) throw std::invalid_argument("t: no history of this episode yet (no estimator tick has run)");
  const double half = 0.5 / history_->rate();
  if (t && (*t < span.from - half || *t > span.to + half))
    throw std::invalid_argument("t: " + seconds_text(*t) + " is outside the history, " + seconds_text(span.from) +
                                " to " + seconds_text(span.to));
}

HistorySpan Session::review_span() const { return history_->span(status().episode); }

HistoryFrame Session::history_at(double t) const {
  if (!std::isfinite(t)) throw std::invalid_argument("t: must be a finite number of seconds");
  const uint64_t episode = status().episode;
  check_in_history(t, history_->span(episode));
  HistoryFrame f;
  history_->nearest(episode, t, 0, f);
  return f;
}

HistoryFrame Session::review(std::optional<double> t, int step) {
  if (t && !std::isfinite(*t)) throw std::invalid_argument("t: must be a finite number of seconds");
  if (fork_progress().active) throw Unavailable("a fork is replaying: review once it is live again");
  if (!wait_applied(pause(), std::chrono::seconds(2)))
    throw Unavailable("the simulation did not pause in 2 s: try again");
  const uint64_t episode = status().episode;
  const HistorySpan span = history_->span(episode);
  check_in_history(t, span);
  std::optional<HistoryFrame> current = reviewed();
  const double at = t ? *t : current ? current->time : span.to;
  HistoryFrame f;
  history_->nearest(episode, at, step, f);
  {
    std::lock_guard lock(out_mutex_);
    review_ = f;
    ++pose_seq_;
    status_.pose_seq = pose_seq_;
  }
  pose_cv_.notify_all();
  return f;
}

std::optional<HistoryFrame> Session::reviewed() const {
  std::lock_guard lock(out_mutex_);
  return review_;
}

uint64_t Session::fork(double t, const std::string& estimator) {
  if (!estimator.empty()) check_estimator(estimator);
  if (fork_progress().active) throw Unavailable("a fork is replaying already: wait until it is live");
  ForkRequest r;
  r.expected = history_at(t);
  r.episode = r.expected.episode;
  if (!estimator.empty()) r.estimator = estimator_names_[static_cast<size_t>(estimator_index(estimator))];
  r.until = r.expected.time;
  r.replay = events_.before(r.until);
  return submit(std::move(r));
}

ForkProgress Session::fork_progress() const {
  std::lock_guard lock(out_mutex_);
  return fork_progress_;
}

void Session::replay_fork_tick() {
  const uint64_t episode = episode_count_;
  apply_due_scenario_events();
  tick_once();
  const double t = episode_->sim().time() - episode_start_time_;
  const double wall = seconds_since(fork_started_);
  if (episode_count_ != episode) {  // diverged: the replay cannot reach its tick
    fork_.reset();
    std::lock_guard lock(out_mutex_);
    fork_progress_.active = false;
    return;
  }
  if (t < fork_->until - 1e-9) {
    std::lock_guard lock(out_mutex_);
    fork_progress_.replayed = t;
    fork_progress_.wall_seconds = wall;
    return;
  }
  const Sim& sim = episode_->sim();
  const HistoryFrame& want = fork_->expected;
  const Privileged& truth = episode_->last_row().truth;
  const bool identical =
      std::equal(want.qpos.begin(), want.qpos.end(), sim.data()->qpos) && truth.as_array() == want.truth.as_array();
  const ForkRequest done = std::move(*fork_);
  fork_.reset();
  scheduled_.clear();  // the replayed events end here; the fork runs live
  next_scheduled_ = 0;
  if (!done.estimator.empty() && done.estimator != estimator_names_[episode_->driver()])
    apply_request(Request(EstimatorRequest{done.estimator}));
  paused_ = false;
  anchor_pacing();
  rtf_wall_ = anchor_wall_, rtf_sim_ = anchor_sim_;
  publish_status();  // before the progress says finished: a reader then sees the live status
  {
    std::lock_guard lock(out_mutex_);
    fork_progress_ = ForkProgress{.finished = true,
                                  .until = done.until,
                                  .replayed = t,
                                  .wall_seconds = wall,
                                  .identical = identical,
                                  .driver = estimator_names_[episode_->driver()]};
  }
  char text[160];
  std::snprintf(text, sizeof text, "forked at t %.2f s: replayed in %.1f s (%.0fx real time), %s; %s drives", t, wall,
                wall > 0 ? t / wall : 0.0, identical ? "the state equals the original's" : "THE STATE DIFFERS",
                estimator_names_[episode_->driver()].c_str());
  post_notice(t, text);
}

void Session::leave_review() {
  {
    std::lock_guard lock(out_mutex_);
    if (!review_) return;
    review_.reset();
  }
  tick_pose_only();
  publish_status();
  pose_cv_.notify_all();
}

}  // namespace set::session
