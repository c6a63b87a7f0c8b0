#pragma once
// The wall time of each estimator's update() at its latest estimator tick (the dashboard's
// "estimator latency"): an estimator is wrapped here before it is added to the episode that runs
// it, and the wrapper times each update().
#include <memory>
#include <vector>

#include "estimator/estimator.h"

namespace set {

class EstimatorTiming {
 public:
  // The estimator, wrapped so that each update() is timed; add the wrappers to the episode in the
  // order they were made.
  std::unique_ptr<Estimator> timed(std::unique_ptr<Estimator> estimator);
  // Each wrapped estimator's latest update() time, µs, in the order wrapped (0 before its first).
  std::vector<double> latest_us() const;

 private:
  std::vector<const double*> latest_;  // each wrapper's latest update() time, µs
};

}  // namespace set
