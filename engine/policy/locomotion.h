#pragma once
// Trot and flying trot at the commanded velocity: Raibert footholds with feedback on the
// *estimated* velocity, swing trajectories tracked in joint space, and the balance controller's
// stance forces holding the *estimated* height at h_walk.
#include <cmath>

#include "engine/policy/balance_controller.h"
#include "engine/policy/fsm_state.h"
#include "engine/policy/gait.h"

namespace set {

class Locomotion : public FsmState {
 public:
  explicit Locomotion(const PolicyConfig& config);
  StateId id() const override { return StateId::Locomotion; }
  void enter(const RobotView& view) override;
  JointTargets run(const PolicyTick& tick) override;
  std::array<double, kNumLegs> stance_phase() const override;
  const Command& smoothed_command() const { return smoothed_; }
  // A leg went from swing to stance in the last run(): a moment to start a skill.
  bool touched_down() const { return touched_down_; }
  // Turn by this angle (rad) on top of the command, e.g. back to the heading before a skill.
  void add_heading_correction(double angle) { heading_correction_ += angle; }
  // The angle (rad) still to turn back; a pending skill starts once it is below kTurnedBack (a skill
  // started while turning back would take the unturned rest as its own heading change).
  double heading_correction() const { return heading_correction_; }
  static constexpr double kTurnedBack = 2.0 * M_PI / 180;  // rad

 private:
  void ramp_command(const Command& goal, double dt);
  Eigen::Vector3d foothold(int leg, const RobotView& view) const;  // body frame, at touchdown
  double ground_z(const RobotView& view, const Eigen::Vector3d& xy, double lift) const;

  PolicyConfig config_;
  BalanceController balance_;
  TrotGait gait_;
  Command smoothed_;
  Eigen::Vector2d velocity_integral_ = Eigen::Vector2d::Zero();  // m/s² of accumulated correction
  double yaw_integral_ = 0;                                        // rad/s²
  std::array<bool, kNumLegs> was_stance_{};
  bool touched_down_ = false;
  double heading_correction_ = 0;  // rad still to turn
  std::array<Eigen::Vector3d, kNumLegs> liftoff_{};       // foot at liftoff, body frame
  std::array<Eigen::Vector3d, kNumLegs> travelled_{};     // body displacement since liftoff
  std::array<Eigen::Vector3d, kNumLegs> nominal_{};       // stance foot under the hip
};

}  // namespace set
