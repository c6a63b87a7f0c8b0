#include "engine/policy/flip.h"

#include <algorithm>
#include <cmath>

#include "common/gravity.h"
#include "engine/policy/stance_targets.h"
#include "estimator/kinematics.h"

namespace set {

namespace {
bool is_left(int leg) { return leg == 1 || leg == 3; }
double outward(int leg) { return is_left(leg) ? 1.0 : -1.0; }
}  // namespace

Flip::Flip(const PolicyConfig& policy, const FlipConfig& config)
    : SkillState(0.45), policy_(policy), config_(config), balance_(policy.locomotion, policy.mass) {}

const char* Flip::phase_name() const {
  static constexpr const char* kNames[] = {"step", "crouch", "push", "flight", "land", "done"};  // in Phase order
  return kNames[static_cast<int>(phase_)];
}

void Flip::begin(Phase phase, double now) {
  phase_ = phase;
  phase_start_ = now;
}

void Flip::enter(const RobotView& view) {
  start(view);
  opened_ = false;
  turned_ = 0;
  begin(Phase::Step, 0);
}

// The lead legs rise with the turn: the front pair for a pitch-up backflip; for a roll, the
// side that goes up (positive roll lifts the left side, y > 0).
bool Flip::is_lead(int leg) const {
  const Eigen::Vector3d hip = hip_position(leg);
  const double rises = config_.axis == 1 ? -config_.direction * hip.x() : config_.direction * hip.y();
  return rises > 0;
}

// Every leg held by PD at its group's pose (which: crouch, tuck or land); abad with the pose gains.
JointTargets Flip::pose(LegTriple FlipGroup::*which, double kp, double kd) const {
  JointTargets t;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegTriple& p = group(leg).*which;
    const Eigen::Vector3d q(outward(leg) * p[0], p[1], p[2]);
    set_leg_pd(t, leg, q, Eigen::Vector3d::Zero(), {config_.pose_kp, kp, kp}, {config_.pose_kd, kd, kd});
  }
  return t;
}

// The plan's torques at progress ∈ [0, 1] of the push, linear between knots: hip and knee by
// feed-forward alone, abad held at the crouch by PD plus its feed-forward; with targets, every
// joint also tracks the knots' targets (hip and knee with the knot's share of push_kp, push_kd).
JointTargets Flip::push(double progress) const {
  JointTargets t = pose(&FlipGroup::crouch, 0, 0);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const FlipGroup& g = group(leg);
    const auto& knots = g.torque;
    const double u = std::clamp(progress, 0.0, 1.0) * static_cast<double>(knots.size() - 1);
    const size_t i = std::min(static_cast<size_t>(u), knots.size() - 2);
    const double f = u - static_cast<double>(i);
    if (!g.target.empty()) {
      Eigen::Vector3d q;
      for (int j = 0; j < 3; ++j) q[j] = g.target[i][j] * (1 - f) + g.target[i + 1][j] * f;
      q[0] *= outward(leg);
      const double w = g.gain[i] * (1 - f) + g.gain[i + 1] * f;
      set_leg_pd(t, leg, q, Eigen::Vector3d::Zero(), {config_.pose_kp, w * config_.push_kp, w * config_.push_kp},
                 {config_.pose_kd, w * config_.push_kd, w * config_.push_kd});
    }
    for (int j = 0; j < 3; ++j) {
      const double tau = knots[i][j] * (1 - f) + knots[i + 1][j] * f;
      t.tau_ff[3 * leg + j] = j == 0 ? outward(leg) * tau : tau;
    }
  }
  return t;
}

// The planted pair holds the trunk; the trailing pair lifts and sets down under its hips, a
// little ahead by the distance the trunk travels meanwhile, at the planted feet's level.
JointTargets Flip::step(const RobotView& view, double progress) const {
  BodyTarget target;
  target.velocity = run_velocity_;
  target.height = view.height;
  std::array<Eigen::Vector3d, kNumLegs> held = view.foot;
  const auto& loco = policy_.locomotion;
  JointTargets t =
      stance_targets(balance_, view, target, push_legs_, held, loco.stance_kd, loco.swing_kp, loco.swing_kd);
  double ground = 0;
  int planted = 0;
  for (int leg = 0; leg < kNumLegs; ++leg)
    if (push_legs_[leg]) ground += view.foot[leg].z(), ++planted;
  ground = planted > 0 ? ground / planted : -policy_.stand.h_walk;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (push_legs_[leg]) continue;
    const Eigen::Vector3d hip = hip_position(leg);
    const double lift = progress < 0.6 ? 0.05 : -0.01;
    Eigen::Vector3d foot(hip.x() + run_velocity_.x() * config_.step_time,
                         hip.y() + outward(leg) * LegGeometry::kAbadToHip, ground + lift);
    set_leg_pd(t, leg, leg_inverse_kinematics(leg, foot), Eigen::Vector3d::Zero(), loco.swing_kp, loco.swing_kd);
  }
  return t;
}

// The estimate says the trunk falls to the touchdown height within open_lead_time.
bool Flip::ground_is_near(const RobotView& view) const {
  if (config_.open_lead_time <= 0 || view.vertical_velocity >= 0) return false;
  const double above = std::max(0.0, view.height - config_.touchdown_height);
  const double vz = view.vertical_velocity;
  const double time_to_ground = (vz + std::sqrt(vz * vz + 2 * kGravityAcceleration * above)) / kGravityAcceleration;
  return time_to_ground <= config_.open_lead_time;
}

JointTargets Flip::run(const PolicyTick& tick) {
  const RobotView& view = tick.view;
  const double now = tick.time_in_state;
  const double t = now - phase_start_;
  turned_ += config_.direction * view.omega[config_.axis] * tick.dt;
  track_heading(tick);
  clear_jump_signal_when_due(view.height, now);
  switch (phase_) {
    case Phase::Step:
      if (t >= config_.step_time) begin(Phase::Crouch, now);
      return step(view, std::clamp(t / std::max(config_.step_time, 1e-3), 0.0, 1.0));
    case Phase::Crouch:
      if (t >= config_.crouch_time || (config_.push_turn > 0 && turned_ >= config_.push_turn)) begin(Phase::Push, now);
      return pose(&FlipGroup::crouch, config_.pose_kp, config_.pose_kd);
    case Phase::Push:
      if (t >= config_.push_time) begin(Phase::Flight, now);
      return push(t / config_.push_time);
    case Phase::Flight: {
      if (!opened_ && (turned_ >= config_.open_turn || ground_is_near(view))) opened_ = true;
      const bool falling = view.vertical_velocity < 0;
      if (t >= config_.max_flight_time || (opened_ && falling && view.height <= config_.touchdown_height)) {
        jump_signal_ = false;
        begin(Phase::Land, now);
      }
      if (!opened_) return pose(&FlipGroup::tuck, config_.tuck_kp, config_.tuck_kd);
      return pose(&FlipGroup::land, config_.land_kp, config_.land_kd);
    }
    case Phase::Land:
      if (t >= config_.landing_time) begin(Phase::Done, now);
      return pose(&FlipGroup::land, config_.land_kp, config_.land_kd);
    case Phase::Done:
      break;
  }
  return pose(&FlipGroup::land, config_.land_kp, config_.land_kd);
}

std::optional<StateId> Flip::next(const PolicyTick&) const {
  if (phase_ == Phase::Done) return StateId::Locomotion;
  return std::nullopt;
}

std::array<double, kNumLegs> Flip::stance_phase() const {
  std::array<double, kNumLegs> p{};
  for (int leg = 0; leg < kNumLegs; ++leg)
    p[leg] = phase_ == Phase::Flight || (phase_ == Phase::Step && !push_legs_[leg]) ? -1.0 : 0.5;
  return p;
}

}  // namespace set
