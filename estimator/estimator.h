#pragma once
#include <string_view>

#include "estimator/attention.h"
#include "estimator/types.h"

namespace set {

class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual void reset() = 0;  // new episode
  virtual Privileged update(const Observation& o, const ImuExtension& imu) = 0;  // once per tick
  virtual std::string_view name() const = 0;
  // The attention of the latest tick, for estimators that attend over a window (SET); none for
  // the others. Valid until the next update().
  virtual const AttentionSnapshot* attention() const { return nullptr; }
};

}  // namespace set
