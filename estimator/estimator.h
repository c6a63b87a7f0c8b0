#pragma once
#include <string_view>

#include "estimator/attention.h"
#include "estimator/types.h"

namespace set {

// What an estimator that feeds back its own past outputs offers for teacher-forced scoring: the
// o' it fed back at the latest tick replaced by the truth, so that its context holds true o'.
class TeacherForcing {
 public:
  virtual ~TeacherForcing() = default;
  virtual void replace_last_feedback(const Privileged& truth) = 0;
};

// One estimator: updated once per 50 Hz tick with o and the IMU extension, it returns ô'. What
// some estimators offer beyond that comes as small optional interfaces, null when not offered.
class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual void reset() = 0;  // new episode
  virtual Privileged update(const Observation& o, const ImuExtension& imu) = 0;  // once per tick
  virtual std::string_view name() const = 0;
  // The attention of the latest tick, for estimators that attend over a window (SET); none for
  // the others. Valid until the next update().
  virtual const AttentionSnapshot* attention() const { return nullptr; }
  // Teacher forcing, for estimators that feed back their own past outputs (SET); none for the others.
  virtual TeacherForcing* teacher_forcing() { return nullptr; }
};

}  // namespace set
