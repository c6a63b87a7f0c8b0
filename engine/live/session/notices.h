#pragma once
// The notices a live session reports to its clients (the dashboard's notice line): a request
// clamped or refused, an estimator's fault, what became of a skill (the policy's report), a fork,
// and the new episode after a divergence or an error. The latest one and how many this episode
// had; the sim thread posts, any thread reads.
#include <cstddef>
#include <mutex>
#include <string>
#include <vector>

#include "engine/robot/episode.h"

namespace set::session {

// A notice, as the dashboard shows it.
struct RequestNotice {
  double time = -1;  // s of scenario time
  std::string text;  // "jump refused: a skill is already running", "command: vx clamped to [...]"
};

class Notices {
 public:
  void post(double time, std::string text);
  void clear();  // a new episode: no notice, no fault or skill report noticed yet
  // The latest notice of this episode (time < 0: none) and how many it had.
  void read(RequestNotice& latest, int& count) const;

  // Sim thread. Posts each fault of the episode's not posted yet (start_time: the sim time the
  // episode began; driver: the driving estimator, whose fault also says to choose another).
  void post_new_faults(const std::vector<EstimatorFault>& faults, int driver, double start_time);
  // Sim thread. Posts the policy's skill report at scenario time t when it is new; true then.
  bool post_if_new(const Policy::SkillReport& report, double t);

 private:
  mutable std::mutex mutex_;
  RequestNotice latest_;
  int count_ = 0;
  size_t faults_posted_ = 0;      // of the episode's estimator_faults() (sim thread)
  int skill_reports_posted_ = 0;  // the policy's skill_report().seq posted last (sim thread)
};

}  // namespace set::session
