#pragma once
// Counts heap allocations made by this thread while a MallocCounter is alive: malloc (and so
// operator new and Eigen's aligned_malloc) is interposed in test_estimator (malloc_counter.cpp).
#include <cstddef>

namespace set::test {

struct MallocCounter {
  MallocCounter();
  ~MallocCounter();
  size_t count() const;
};

}  // namespace set::test
