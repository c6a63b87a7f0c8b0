// The estimator timing: a wrapped estimator answers as the estimator itself does, and each
// wrapper's latest update() time is read back in the order wrapped, 0 before its first update.
#include "engine/robot/estimator_timing.h"

#include <gtest/gtest.h>

#include <chrono>

namespace set {
namespace {

// Answers its count of updates as h and takes at least `busy` of the steady clock per update
// (spinning on the clock: no sleep).
class CountingEstimator : public Estimator {
 public:
  CountingEstimator(std::string name, std::chrono::microseconds busy) : name_(std::move(name)), busy_(busy) {}
  void reset() override { updates_ = 0; }
  Privileged update(const Observation&, const ImuExtension&) override {
    const auto until = std::chrono::steady_clock::now() + busy_;
    while (std::chrono::steady_clock::now() < until) {
    }
    return {static_cast<double>(++updates_), 0, 0, 0};
  }
  std::string_view name() const override { return name_; }

 private:
  std::string name_;
  std::chrono::microseconds busy_;
  int updates_ = 0;
};

TEST(EstimatorTiming, EachWrappedEstimatorsLatestUpdateTimeInTheOrderWrapped) {
  using namespace std::chrono_literals;
  EstimatorTiming timing;
  auto fast = timing.timed(std::make_unique<CountingEstimator>("fast", 0us));
  auto slow = timing.timed(std::make_unique<CountingEstimator>("slow", 300us));
  EXPECT_EQ(fast->name(), "fast");
  EXPECT_EQ(slow->name(), "slow");
  EXPECT_EQ(fast->attention(), nullptr);
  EXPECT_EQ(timing.latest_us(), (std::vector<double>{0, 0})) << "before any update";

  Observation o;
  ImuExtension imu;
  EXPECT_EQ(slow->update(o, imu).h, 1.0);
  EXPECT_EQ(slow->update(o, imu).h, 2.0);
  std::vector<double> us = timing.latest_us();
  ASSERT_EQ(us.size(), 2u);
  EXPECT_EQ(us[0], 0.0) << "fast has not run";
  EXPECT_GE(us[1], 300.0) << "slow's update takes at least 300 µs of the steady clock";
  slow->reset();
  EXPECT_EQ(slow->update(o, imu).h, 1.0) << "reset reaches the wrapped estimator";
}

}  // namespace
}  // namespace set
