#pragma once
// A SET scored teacher-forced inside an episode (DESIGN.md "How estimators are scored"): after
// each update its fed-back o' token is replaced by the simulator's truth, so its context holds
// true o'. Only ever a shadow for scoring: it reads the truth, so it never drives the policy.
#include <memory>
#include <string>

#include "engine/robot/sim.h"
#include "estimator/set/set_inference.h"

namespace set {

class TeacherForcedSet : public Estimator {
 public:
  TeacherForcedSet(std::unique_ptr<SetEstimator> set, const Sim& sim, std::string name)
      : set_(std::move(set)), sim_(sim), name_(std::move(name)) {}
  void reset() override { set_->reset(); }
  Privileged update(const Observation& o, const ImuExtension& imu) override {
    Privileged estimate = set_->update(o, imu);
    set_->replace_last_feedback(sim_.truth());  // the truth of this tick, as the row records it
    return estimate;
  }
  std::string_view name() const override { return name_; }

 private:
  std::unique_ptr<SetEstimator> set_;
  const Sim& sim_;
  std::string name_;
};

}  // namespace set
