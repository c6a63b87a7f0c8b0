#pragma once
// Trot timing: diagonal pairs (FR+RL, FL+RR) half a cycle apart; stance for the first duty
// fraction of each leg's cycle. The duty switches (trot ↔ flying trot) only at a cycle boundary.
#include <array>
#include <cmath>

#include "estimator/types.h"

namespace set {

class TrotGait {
 public:
  void reset(double duty) {
    phase_ = 0;
    duty_ = duty;
  }
  // Advances by dt of a cycle of length period; next_duty applies from the next cycle on.
  void advance(double dt, double period, double next_duty) {
    phase_ += dt / period;
    if (phase_ >= 1.0) {
      phase_ -= std::floor(phase_);
      duty_ = next_duty;
    }
  }
  double leg_phase(int leg) const {
    double p = phase_ + kOffset[leg];
    return p - std::floor(p);
  }
  bool in_stance(int leg) const { return leg_phase(leg) < duty_; }
  double stance_progress(int leg) const { return leg_phase(leg) / duty_; }           // 0..1 in stance
  double swing_progress(int leg) const { return (leg_phase(leg) - duty_) / (1 - duty_); }  // 0..1 in swing
  double duty() const { return duty_; }

 private:
  static constexpr std::array<double, kNumLegs> kOffset{0.0, 0.5, 0.5, 0.0};  // FR, FL, RR, RL
  double phase_ = 0, duty_ = 0.5;
};

}  // namespace set
