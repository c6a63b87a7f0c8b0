#pragma once
// Counts heap allocations made by this thread while a MallocCounter is alive: malloc (and so
// operator new and Eigen's aligned_malloc) is interposed in test_estimator (malloc_counter.cpp).
#include <cstddef>
#include <cstdint>
#include <functional>

#include "common/random.h"
#include "estimator/estimator.h"

namespace set::test {

struct MallocCounter {
  MallocCounter();
  ~MallocCounter();
  size_t count() const;
};

// The heap allocations made while `ticks` observations of N(0, 1) values (drawn from seed) go
// through est.update(); each estimate is handed to check, if given.
inline size_t allocations_over_updates(Estimator& est, int ticks, uint64_t seed,
                                       const std::function<void(const Privileged&)>& check = {}) {
  Observation o;
  ImuExtension imu;
  Rng rng(seed);
  MallocCounter counter;
  for (int t = 0; t < ticks; ++t) {
    for (double& v : o.values) v = rng.normal();
    const Privileged p = est.update(o, imu);
    if (check) check(p);
  }
  return counter.count();
}

}  // namespace set::test
