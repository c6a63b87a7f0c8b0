#include "engine/robot/estimator_timing.h"

#include <chrono>

namespace set {

namespace {

// Times the update() of the estimator it wraps; everything else passes through.
class TimedEstimator : public Estimator {
 public:
  explicit TimedEstimator(std::unique_ptr<Estimator> inner) : inner_(std::move(inner)) {}
  void reset() override { inner_->reset(); }
  Privileged update(const Observation& o, const ImuExtension& imu) override {
    using Clock = std::chrono::steady_clock;
    auto t0 = Clock::now();
    Privileged p = inner_->update(o, imu);
    last_us_ = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    return p;
  }
  std::string_view name() const override { return inner_->name(); }
  const AttentionSnapshot* attention() const override { return inner_->attention(); }
  const double* last_us() const { return &last_us_; }

 private:
  std::unique_ptr<Estimator> inner_;
  double last_us_ = 0;
};

}  // namespace

std::unique_ptr<Estimator> EstimatorTiming::timed(std::unique_ptr<Estimator> estimator) {
  auto wrapper = std::make_unique<TimedEstimator>(std::move(estimator));
  latest_.push_back(wrapper->last_us());
  return wrapper;
}

std::vector<double> EstimatorTiming::latest_us() const {
  std::vector<double> us(latest_.size());
  for (size_t i = 0; i < latest_.size(); ++i) us[i] = *latest_[i];
  return us;
}

}  // namespace set
