#pragma once
// An estimator scored teacher-forced inside an episode: after each update the o' it fed back is
// replaced by the simulator's truth (its TeacherForcing interface), so its context holds true o'.
// Only ever a shadow for scoring: it reads the truth, so it never drives the policy.
#include <memory>
#include <string>

#include "engine/robot/sim.h"
#include "estimator/estimator.h"

namespace set {

class TeacherForcedEstimator : public Estimator {
 public:
  // `estimator` must offer teacher forcing (teacher_forcing() not null).
  TeacherForcedEstimator(std::unique_ptr<Estimator> estimator, const Sim& sim, std::string name)
      : estimator_(std::move(estimator)), forcing_(*estimator_->teacher_forcing()), sim_(sim), name_(std::move(name)) {}
  void reset() override { estimator_->reset(); }
  Privileged update(const Observation& o, const ImuExtension& imu) override {
    Privileged estimate = estimator_->update(o, imu);
    forcing_.replace_last_feedback(sim_.truth());  // the truth of this tick, as the row records it
    return estimate;
  }
  std::string_view name() const override { return name_; }

 private:
  std::unique_ptr<Estimator> estimator_;
  TeacherForcing& forcing_;
  const Sim& sim_;
  std::string name_;
};

}  // namespace set
