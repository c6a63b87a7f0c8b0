#pragma once
// An estimator gone bad, for the fault tests: `none`'s estimate for its first `good` updates after
// each reset, then NaN in every target.
#include <cmath>
#include <string>

#include "estimator/estimator.h"

namespace set::test {

class NonFiniteEstimator : public Estimator {
 public:
  NonFiniteEstimator(std::string name, int good, double h_walk) : name_(std::move(name)), good_(good), h_walk_(h_walk) {}
  void reset() override { updates_ = 0; }
  Privileged update(const Observation& o, const ImuExtension&) override {
    if (updates_++ < good_) return {h_walk_, o.cmd(0), o.cmd(1), 0.0};
    const double nan = std::nan("");
    return {nan, nan, nan, nan};
  }
  std::string_view name() const override { return name_; }

 private:
  std::string name_;
  int good_, updates_ = 0;
  double h_walk_;
};

}  // namespace set::test
