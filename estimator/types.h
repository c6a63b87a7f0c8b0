#pragma once
// The paper's observations, as docs/formats.md fixes them. Plain arrays; SI units.
#include <array>
#include <cmath>
#include <cstddef>

namespace set {

constexpr int kNumLegs = 4;    // FR, FL, RR, RL
constexpr int kNumJoints = 12; // per leg: abad, hip, knee
constexpr int kObsDim = 47;
constexpr int kPrivDim = 4;
constexpr int kMaxImuSamples = 64;  // physics steps per estimator tick, at most

// o (47): non-privileged observation, noisy.
struct Observation {
  // Offsets into values, in docs/formats.md's order.
  static constexpr int kOmega = 0;     // body angular velocity, rad/s (3)
  static constexpr int kGravity = 3;   // projected gravity in the body frame, unit vector (3)
  static constexpr int kQ = 6;         // joint positions, rad (12)
  static constexpr int kQd = 18;       // joint velocities, rad/s (12)
  static constexpr int kFeet = 30;     // feet relative to trunk, body frame, m (12), FK of measured q
  static constexpr int kCmd = 42;      // vx, vy, yaw rate, target jump height, jump signal (5)
  std::array<double, kObsDim> values{};

  double omega(int i) const { return values[kOmega + i]; }
  double gravity(int i) const { return values[kGravity + i]; }
  double q(int j) const { return values[kQ + j]; }
  double qd(int j) const { return values[kQd + j]; }
  double foot(int leg, int axis) const { return values[kFeet + 3 * leg + axis]; }
  double cmd(int i) const { return values[kCmd + i]; }
};

// o' (4): h = world z of the trunk CoM; v = trunk-CoM linear velocity in the trunk frame.
struct Privileged {
  double h = 0, vx = 0, vy = 0, vz = 0;
  std::array<double, kPrivDim> as_array() const { return {h, vx, vy, vz}; }
  static Privileged from_array(const std::array<double, kPrivDim>& a) { return {a[0], a[1], a[2], a[3]}; }
  bool finite() const { return std::isfinite(h) && std::isfinite(vx) && std::isfinite(vy) && std::isfinite(vz); }
};

// Not part of o: physics-rate IMU samples since the last estimator tick, and the policy's plan.
struct ImuExtension {
  int count = 0;                                     // samples in gyro/accel
  double dt = 0.001;                                 // s between samples
  std::array<std::array<double, 3>, kMaxImuSamples> gyro{};   // rad/s, body frame, noisy + bias
  std::array<std::array<double, 3>, kMaxImuSamples> accel{};  // m/s^2 specific force, body frame
  std::array<double, kNumLegs> stance_phase{};       // planned: 0..1 through stance, -1 in swing
};

}  // namespace set
