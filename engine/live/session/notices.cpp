#include "engine/live/session/notices.h"

namespace set::session {

void Notices::post(double time, std::string text) {
  std::lock_guard lock(mutex_);
  latest_ = {time, std::move(text)};
  ++count_;
}

void Notices::clear() {
  faults_posted_ = 0;
  skill_reports_posted_ = 0;
  std::lock_guard lock(mutex_);
  latest_ = RequestNotice{};
  count_ = 0;
}

void Notices::read(RequestNotice& latest, int& count) const {
  std::lock_guard lock(mutex_);
  latest = latest_;
  count = count_;
}

void Notices::post_new_faults(const std::vector<EstimatorFault>& faults, int driver, double start_time) {
  for (; faults_posted_ < faults.size(); ++faults_posted_) {
    const EstimatorFault& f = faults[faults_posted_];
    post(f.time - start_time, "estimator " + f.name +
                                  " failed: its estimate is not finite (held at its last finite value)" +
                                  (f.estimator == driver ? "; choose another driver" : ""));
  }
}

bool Notices::post_if_new(const Policy::SkillReport& report, double t) {
  if (report.seq == skill_reports_posted_) return false;
  skill_reports_posted_ = report.seq;
  post(t, report.text);
  return true;
}

}  // namespace set::session
