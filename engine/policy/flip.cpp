#include "engine/policy/flip.h"

#include <algorithm>
#include <cmath>

#include "engine/policy/leg_kinematics.h"
#include "engine/policy/stance_targets.h"

namespace set {

namespace {
constexpr double kGravity = 9.81;
constexpr double kFullTurn = 2 * M_PI;
}  // namespace

Flip::Flip(const PolicyConfig& policy, const FlipConfig& config)
    : policy_(policy), config_(config), balance_(policy.locomotion, policy.mass) {}

const char* Flip::phase_name() const {
  switch (phase_) {
    case Phase::Step: return "step";
    case Phase::Crouch: return "crouch";
    case Phase::Rotate: return "rotate";
    case Phase::Launch: return "launch";
    case Phase::Flight: return "flight";
    case Phase::Land: return "land";
    case Phase::Done: return "done";
  }
  return "?";
}

void Flip::begin(Phase phase, double now) {
  phase_ = phase;
  phase_start_ = now;
}

void Flip::enter(const RobotView& view) {
  run_velocity_ = {view.velocity.x(), view.velocity.y(), 0};
  jump_signal_ = true;
  opened_ = false;
  heading_change_ = turned_ = 0;
  pushing_ = {true, true, true, true};
  begin(Phase::Step, 0);
}

// The lead legs rise with the turn: the front pair for a pitch-up backflip; for a roll, the
// side that goes up (positive roll lifts the left side, y > 0).
bool Flip::is_lead(int leg) const {
  const Eigen::Vector3d hip = hip_position(leg);
  const double rises = config_.axis == 1 ? -config_.direction * hip.x() : config_.direction * hip.y();
  return rises > 0;
}

double Flip::extension(const RobotView& view, int leg) const { return (view.foot[leg] - hip_position(leg)).norm(); }

// A foot held at height below its hip: along the trunk's down axis (tucked), or along gravity
// (unfolded for the landing, so the legs meet the ground whatever the trunk's attitude).
Eigen::Vector3d Flip::flight_foot(const RobotView& view, int leg, double height, bool along_gravity) const {
  const Eigen::Vector3d hip = hip_position(leg);
  const Eigen::Vector3d lateral(0, (hip.y() > 0 ? 1.0 : -1.0) * LegGeometry::kAbadToHip, 0);
  const Eigen::Vector3d down = along_gravity ? view.gravity : Eigen::Vector3d(0, 0, -1);
  return hip + lateral + height * down;
}

JointTargets Flip::stance(const RobotView& view, const BodyTarget& target, const std::array<bool, kNumLegs>& legs,
                          double foot_height) const {
  std::array<Eigen::Vector3d, kNumLegs> feet;
  for (int leg = 0; leg < kNumLegs; ++leg) feet[leg] = flight_foot(view, leg, foot_height, false);
  return stance_targets(balance_, view, target, legs, feet, policy_.locomotion.stance_kd, config_.flight_kp,
                        config_.flight_kd);
}

// The planted pair holds the trunk; the trailing pair lifts and sets down under its hips, a
// little ahead by the distance the trunk travels in the crouch, at the planted feet's level.
JointTargets Flip::step(const RobotView& view, double progress) const {
  BodyTarget target;
  target.velocity = run_velocity_;
  target.height = view.height;
  JointTargets t = stance(view, target, planted_, config_.tuck_foot_height);
  double ground = 0;
  int planted = 0;
  for (int leg = 0; leg < kNumLegs; ++leg)
    if (planted_[leg]) ground += view.foot[leg].z(), ++planted;
  ground = planted > 0 ? ground / planted : -policy_.stand.h_walk;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (planted_[leg]) continue;
    const Eigen::Vector3d hip = hip_position(leg);
    const double lift = progress < 0.6 ? 0.05 : -0.01;
    Eigen::Vector3d foot(hip.x() + run_velocity_.x() * config_.crouch_time,
                         hip.y() + (hip.y() > 0 ? 1.0 : -1.0) * LegGeometry::kAbadToHip, ground + lift);
    set_leg_pd(t, leg, leg_inverse_kinematics(leg, foot), Eigen::Vector3d::Zero(), policy_.locomotion.swing_kp,
               policy_.locomotion.swing_kd);
  }
  return t;
}

JointTargets Flip::push(const RobotView& view, const BodyTarget& base, double rate, double share) {
  BodyTarget target = base;
  target.spin_axis = config_.axis;
  target.spin_accel = share * config_.direction *
                      std::clamp(config_.spin_gain * (config_.spin_rate - rate), 0.0, config_.spin_accel_max);
  return stance(view, target, pushing_, config_.tuck_foot_height);
}

JointTargets Flip::run(const PolicyTick& tick) {
  const RobotView& view = tick.view;
  now_ = tick.time_in_state;
  const double t = now_ - phase_start_;
  const double rate = config_.direction * view.omega[config_.axis];
  turned_ += rate * tick.dt;
  heading_change_ += view.omega.dot(-view.gravity) * tick.dt;  // about the world vertical
  if (view.height >= target_height_ || now_ >= 1.0) jump_signal_ = false;
  BodyTarget target;
  target.velocity = run_velocity_;
  switch (phase_) {
    case Phase::Step:
      if (t >= config_.step_time) begin(Phase::Crouch, now_);
      return step(view, std::clamp(t / std::max(config_.step_time, 1e-3), 0.0, 1.0));
    case Phase::Crouch:
      if (t >= config_.crouch_time) begin(Phase::Rotate, now_);
      target.height = config_.crouch_height;
      (config_.axis == 1 ? target.pitch : target.roll) = -config_.direction * config_.crouch_tilt;
      return stance(view, target, pushing_, config_.tuck_foot_height);
    case Phase::Rotate: {
      bool released = false;
      for (int leg = 0; leg < kNumLegs; ++leg)
        if (is_lead(leg) && (turned_ >= config_.lead_release || extension(view, leg) >= config_.leg_extension_limit))
          released = true;
      if (released || t >= config_.push_timeout) {
        for (int leg = 0; leg < kNumLegs; ++leg) pushing_[leg] = !is_lead(leg);
        begin(Phase::Launch, now_);
      }
      target.vertical_accel = config_.rotate_accel;
      return push(view, target, rate, 1.0);
    }
    case Phase::Launch: {
      bool extended = false;
      for (int leg = 0; leg < kNumLegs; ++leg)
        extended = extended || (pushing_[leg] && extension(view, leg) >= config_.leg_extension_limit);
      if (extended || t >= config_.push_timeout) {
        begin(Phase::Flight, now_);
        break;
      }
      const double needed = std::sqrt(2 * kGravity * std::max(0.0, target_height_ - view.height));
      target.vertical_accel =
          std::clamp(config_.push_velocity_gain * (needed - view.vertical_velocity), 0.0, config_.push_accel_max);
      return push(view, target, rate, config_.launch_spin);
    }
    default:
      break;
  }
  if (phase_ == Phase::Flight) {
    const double t_flight = now_ - phase_start_;
    // Unfold once the turn is due to complete within open_time at the present rate.
    const double left = kFullTurn - turned_;
    if (!opened_ && left <= config_.open_time * std::max(rate, 1.0)) {
      opened_ = true;
      opened_at_ = t_flight;
    }
    JointTargets out;
    int compressed = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const double height = opened_ ? config_.landing_foot_height : config_.tuck_foot_height;
      const Eigen::Vector3d foot = flight_foot(view, leg, height, opened_);
      if (opened_ && t_flight - opened_at_ > 0.03 &&
          extension(view, leg) < (foot - hip_position(leg)).norm() - config_.touchdown_compression)
        ++compressed;
      set_leg_pd(out, leg, leg_inverse_kinematics(leg, foot), Eigen::Vector3d::Zero(), config_.flight_kp,
                 config_.flight_kd);
    }
    const bool falling = view.vertical_velocity < 0, low = view.height <= policy_.stand.h_walk;
    if (t_flight >= config_.max_flight_time || (opened_ && falling && (compressed >= 2 || low))) {
      jump_signal_ = false;
      begin(Phase::Land, now_);
    }
    return out;
  }
  if (phase_ == Phase::Land && t >= config_.landing_time) begin(Phase::Done, now_);
  target.height = policy_.stand.h_walk;
  return stance(view, target, {true, true, true, true}, config_.landing_foot_height);
}

std::optional<StateId> Flip::next(const PolicyTick&) const {
  if (phase_ == Phase::Done) return StateId::Locomotion;
  return std::nullopt;
}

std::array<double, kNumLegs> Flip::stance_phase() const {
  std::array<double, kNumLegs> p{};
  for (int leg = 0; leg < kNumLegs; ++leg)
    p[leg] = phase_ == Phase::Flight || (phase_ == Phase::Launch && !pushing_[leg]) ||
                     (phase_ == Phase::Step && !planted_[leg])
                 ? -1.0
                 : 0.5;
  return p;
}

}  // namespace set
