// The worked example of docs/extending.md, "Adding an estimator": a leg-odometry estimator in one
// file and one registration. It reads only o: the feet positions relative to the trunk (body frame,
// from forward kinematics of the measured q) and the projected gravity.
//   h: the depth of the lowest foot below the trunk along gravity, plus the foot radius
//   v: minus the change of the two lowest feet's positions since the last tick, over the tick
//      (a stance foot stands still on the ground, so the trunk moves against it)
#include <algorithm>
#include <array>

#include "estimator/registry/registry.h"
#include "estimator/robot_geometry.h"

namespace set::example {

class LegOdometryEstimator : public Estimator {
 public:
  explicit LegOdometryEstimator(std::string name) : name_(std::move(name)) {}
  void reset() override { has_last_ = false; }

  Privileged update(const Observation& o, const ImuExtension&) override {
    std::array<double, kNumLegs> depth{};  // each foot's depth below the trunk, along gravity
    for (int leg = 0; leg < kNumLegs; ++leg)
      for (int axis = 0; axis < 3; ++axis) depth[leg] += o.foot(leg, axis) * o.gravity(axis);
    std::array<int, kNumLegs> order{0, 1, 2, 3};
    std::sort(order.begin(), order.end(), [&](int a, int b) { return depth[a] > depth[b]; });
    Privileged estimate{depth[order[0]] + LegGeometry::kFootRadius, 0, 0, 0};
    if (has_last_) {
      double v[3] = {0, 0, 0};
      for (int leg : {order[0], order[1]})
        for (int axis = 0; axis < 3; ++axis) v[axis] -= (o.foot(leg, axis) - last_.foot(leg, axis)) / kTick / 2;
      estimate.vx = v[0], estimate.vy = v[1], estimate.vz = v[2];
    }
    last_ = o;
    has_last_ = true;
    return estimate;
  }
  std::string_view name() const override { return name_; }

 private:
  static constexpr double kTick = 0.02;  // s: the 50 Hz estimator tick
  std::string name_;
  Observation last_;
  bool has_last_ = false;
};

// The one registration: made from the project's configs alone (it has none), no training.
const bool registered = [] {
  EstimatorKind kind;
  kind.name = "legodo";
  kind.summary = "leg odometry from the feet positions in o (the extending.md example)";
  kind.made = EstimatorKind::Made::FromConfig;  // no weights, no training
  kind.make = [](const EstimatorSource& s) { return std::make_unique<LegOdometryEstimator>(s.name); };
  kind.paper_label = "Leg odometry";  // a row of the paper suite's tables
  register_estimator_kind(kind);
  return true;
}();

}  // namespace set::example
