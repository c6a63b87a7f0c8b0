#pragma once
// The two reference estimators: `truth` (the only one that sees the simulator) and `none`
// (the paper's "w/o Estimator": h = h*_walk, v = the commanded velocity).
#include "engine/robot/sim.h"
#include "estimator/estimator.h"

namespace set {

class TruthEstimator : public Estimator {
 public:
  explicit TruthEstimator(const Sim& sim) : sim_(sim) {}
  void reset() override {}
  Privileged update(const Observation&, const ImuExtension&) override { return sim_.truth(); }
  std::string_view name() const override { return "truth"; }

 private:
  const Sim& sim_;
};

class NoEstimator : public Estimator {
 public:
  explicit NoEstimator(double h_walk) : h_walk_(h_walk) {}
  void reset() override {}
  Privileged update(const Observation& o, const ImuExtension&) override {
    return {h_walk_, o.cmd(0), o.cmd(1), 0.0};
  }
  std::string_view name() const override { return "none"; }

 private:
  double h_walk_;
};

}  // namespace set
