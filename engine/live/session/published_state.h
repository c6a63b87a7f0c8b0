#pragma once
// What the live session's sim thread publishes for the other threads, under one lock: its status,
// the live pose (for the renderer) and the history entry under the review cursor, which pose()
// answers instead of the live pose while there is one.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "engine/live/session/notices.h"
#include "engine/live/session/state_history.h"

namespace set::session {

struct SessionStatus {
  double time = 0;
  bool paused = false;
  double speed = 1;
  double real_time_factor = 0;
  std::string state, driver, policy;
  uint64_t seed = 0, episode = 0, last_sample = 0, pose_seq = 0, applied_request = 0;
  Command command;
  int reset_triggers = 0, divergences = 0;
  double scenario_time = 0;  // s since the episode began
  bool reviewed = false;  // an entry of the history under the review cursor, not the live pose (the scenario's clock)
  // The latest notice of this episode (time < 0: none): a request clamped or refused, an
  // estimator fault, or what became of a skill (the policy's report).
  RequestNotice last_notice;
  int notices = 0;  // notices in this episode
  // Estimators whose estimate went non-finite in this episode (held at their last finite value).
  std::vector<std::string> faulted_estimators;
  bool reviewing = false;   // the sim is paused and the dashboard shows the history at review_time
  double review_time = -1;  // s, scenario time of the reviewed entry
};

struct PoseSnapshot {
  uint64_t seq = 0;  // increments every tick (and every move of the review cursor)
  double time = 0;
  double scenario_time = 0;  // s since the episode began
  bool reviewed = false;     // an entry of the history under the review cursor, not the live pose
  StateId state = StateId::Passive;
  std::vector<double> qpos;
};

class PublishedState {
 public:
  // The status as the sim thread made it (its pose_seq is filled in here).
  void publish_status(SessionStatus status);
  // The live pose, written in place by fill(PoseSnapshot&) (its qpos keeps its room), numbered
  // anew. Wakes no one: notify_pose() does.
  template <typename Fill>
  void publish_pose(Fill&& fill) {
    std::lock_guard lock(mutex_);
    ++pose_.seq;
    fill(pose_);
  }
  void notify_pose() const { pose_cv_.notify_all(); }
  // Pose() answers this entry from now on (a new pose number); wakes the pose's waiters.
  void review(const HistoryFrame& entry);
  bool leave_review();  // pose() answers the live pose again; false when there was no review

  // The status with the review's fields (notices: the caller's to fill).
  SessionStatus status() const;
  // The reviewed entry as a pose, else the live pose.
  PoseSnapshot pose() const;
  std::optional<HistoryFrame> reviewed() const;
  bool has_published() const;  // a telemetry row or a pose so far
  // Waits until a pose numbered above after_seq exists (or the timeout, or stopping()); returns
  // the newest number.
  uint64_t wait_pose(uint64_t after_seq, std::chrono::milliseconds timeout,
                     const std::function<bool()>& stopping) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable pose_cv_;
  SessionStatus status_;
  PoseSnapshot pose_;                   // seq: the newest pose number, the review's included
  std::optional<HistoryFrame> review_;  // the reviewed entry (written by review() and the sim thread)
};

}  // namespace set::session
