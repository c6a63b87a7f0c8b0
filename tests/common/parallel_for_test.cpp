// parallel_for: every index once on any thread count, and a job's exception reaches the caller
// (the lowest index's, whatever the thread count) instead of ending the program.
#include "common/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

namespace set {
namespace {

TEST(ParallelFor, RunsEveryIndexExactlyOnceOnAnyThreadCount) {
  for (int threads : {1, 2, 5}) {
    std::vector<std::atomic<int>> runs(37);
    parallel_for(37, threads, [&](int i) { ++runs[i]; });
    for (int i = 0; i < 37; ++i) EXPECT_EQ(runs[i].load(), 1) << "index " << i << ", " << threads << " threads";
  }
  parallel_for(0, 2, [](int) { FAIL() << "no job for count 0"; });
}

TEST(ParallelFor, RethrowsTheLowestFailingIndexAndStartsNoNewJobAfterIt) {
  for (int threads : {1, 2, 4}) {
    std::atomic<int> started{0};
    try {
      parallel_for(100, threads, [&](int i) {
        ++started;
        if (i == 3 || i == 7) throw std::runtime_error("job " + std::to_string(i));
      });
      FAIL() << "no exception reached the caller";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "job 3") << threads << " threads";
    }
    EXPECT_LT(started.load(), 100) << "jobs after the failure are not started";
  }
}

}  // namespace
}  // namespace set
