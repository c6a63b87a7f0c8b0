// Time travel in the live session: the review of a stored tick of the history (the sim paused,
// pose() and attention() answering that tick) and the fork (fork_replay.h), which replays the
// episode from its seed and the events before a tick, unpaced, checks the replayed state against
// the recorded one bit for bit and goes on live from there.
#include <cmath>

#include "common/text.h"
#include "engine/live/session/session.h"

namespace set::session {

// A time within half a tick of this episode's entries (nullopt: any, once there is one).
void Session::check_in_history(std::optional<double> t, const HistorySpan& span) const {
  if (span.count == 0) throw std::invalid_argument("t: no history of this episode yet (no estimator tick has run)");
  const double half = 0.5 / history().rate();
  if (t && (*t < span.from - half || *t > span.to + half))
    throw std::invalid_argument("t: " + seconds_text(*t) + " is outside the history, " + seconds_text(span.from) +
                                " to " + seconds_text(span.to));
}

HistorySpan Session::review_span() const { return history().span(status().episode); }

HistoryFrame Session::history_at(double t) const {
  if (!std::isfinite(t)) throw std::invalid_argument("t: must be a finite number of seconds");
  const uint64_t episode = status().episode;
  check_in_history(t, history().span(episode));
  HistoryFrame f;
  history().nearest(episode, t, 0, f);
  return f;
}

HistoryFrame Session::review(std::optional<double> t, int step) {
  if (t && !std::isfinite(*t)) throw std::invalid_argument("t: must be a finite number of seconds");
  if (fork_progress().active) throw Unavailable("a fork is replaying: review once it is live again");
  if (!wait_applied(pause(), std::chrono::seconds(2)))
    throw Unavailable("the simulation did not pause in 2 s: try again");
  const uint64_t episode = status().episode;
  const HistorySpan span = history().span(episode);
  check_in_history(t, span);
  std::optional<HistoryFrame> current = reviewed();
  const double at = t ? *t : current ? current->time : span.to;
  HistoryFrame f;
  history().nearest(episode, at, step, f);
  published_.review(f);
  return f;
}

std::optional<HistoryFrame> Session::reviewed() const { return published_.reviewed(); }

uint64_t Session::fork(double t, const std::string& estimator) {
  const std::string driver = estimator.empty() ? "" : estimators_.check(estimator);
  if (fork_progress().active) throw Unavailable("a fork is replaying already: wait until it is live");
  ForkRequest r;
  r.expected = history_at(t);
  r.episode = r.expected.episode;
  r.estimator = driver;
  r.until = r.expected.time;
  r.replay = events_.before(r.until);
  return submit(std::move(r));
}

ForkProgress Session::fork_progress() const { return fork_.progress(); }

void Session::replay_fork_tick() {
  const uint64_t episode = current_.number();
  apply_due_scenario_events();
  tick_once();
  const double t = scenario_time();
  const double wall = fork_.seconds();
  if (current_.number() != episode) {  // diverged: the replay cannot reach its tick
    fork_.abandon();
    return;
  }
  if (fork_.short_of(t, wall)) return;
  bool identical = false;
  const ForkRequest done = fork_.reach(episode_->sim().data()->qpos, episode_->last_row().truth, identical);
  player_.reset();  // the replayed events end here; the fork runs live
  if (!done.estimator.empty() && done.estimator != driver_name())
    apply_request(Request(EstimatorRequest{done.estimator}));
  pacing_.run_from(episode_->sim().time());
  publish_status();  // before the progress says finished: a reader then sees the live status
  post_notice(t, fork_.finished(done, t, wall, identical, driver_name()));
}

void Session::leave_review() {
  if (!published_.leave_review()) return;
  tick_pose_only();
  publish_status();
  published_.notify_pose();
}

}  // namespace set::session
