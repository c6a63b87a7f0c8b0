#include "engine/policy/policy.h"

#include "engine/policy/locomotion.h"
#include "engine/policy/passive.h"
#include "engine/policy/recover.h"
#include "engine/policy/running_jump.h"
#include "engine/policy/stand.h"
#include "engine/policy/stand_up.h"

namespace set {

Policy::Policy(const PolicyConfig& config) : config_(config) {
  states_[static_cast<int>(StateId::Passive)] = std::make_unique<Passive>();
  states_[static_cast<int>(StateId::StandUp)] = std::make_unique<StandUp>(config);
  states_[static_cast<int>(StateId::Stand)] = std::make_unique<Stand>(config);
  states_[static_cast<int>(StateId::Locomotion)] = std::make_unique<Locomotion>(config);
  states_[static_cast<int>(StateId::Recover)] = std::make_unique<Recover>(config.recover);
  // StateId::Skill: the skill slot. Backflip and sideflip plug in beside the running jump.
  states_[static_cast<int>(StateId::Skill)] = std::make_unique<RunningJump>(config, config.jump);
  reset();
}

Policy::~Policy() = default;

FsmState& Policy::state_for(StateId id) {
  auto& s = states_[static_cast<int>(id)];
  return s ? *s : *states_[static_cast<int>(StateId::Locomotion)];
}

void Policy::reset(StateId start) {
  current_ = &state_for(start);
  pending_start_ = start;
  fresh_ = true;
  time_in_state_ = tilted_time_ = 0;
  reset_triggers_ = 0;
  triggered_now_ = false;
  pending_skill_ = active_skill_ = Skill::None;
}

void Policy::switch_to(StateId id, const RobotView& view) {
  current_ = &state_for(id);
  time_in_state_ = 0;
  current_->enter(view);
}

JointTargets Policy::update(const Observation& o, const Privileged& estimate, const ImuExtension& imu,
                            const Command& command) {
  RobotView view = RobotView::from(o, estimate);
  if (fresh_) {  // the first tick of an episode enters the start state with a real view
    fresh_ = false;
    switch_to(pending_start_, view);
  }
  // Reset-policy trigger (paper, "Reset Policy"): tilted beyond ε_r and low, held 0.1 s.
  triggered_now_ = false;
  bool low = !height_available_ || estimate.h < config_.stand.h_walk;
  bool tilted = view.upright < config_.stand.reset_cos_threshold;
  tilted_time_ = (tilted && low) ? tilted_time_ + dt_ : 0;
  bool can_trigger = state() == StateId::Locomotion || state() == StateId::Stand || state() == StateId::Skill;
  if (state() == StateId::Skill && static_cast<RunningJump&>(*current_).masks_reset_trigger()) tilted_time_ = 0;
  if (can_trigger && tilted_time_ >= config_.stand.reset_hold_time) {
    pending_skill_ = Skill::None;
    triggered_now_ = true;
    ++reset_triggers_;
    tilted_time_ = 0;
    switch_to(StateId::Recover, view);
  }
  PolicyTick tick{view, command, imu, dt_, time_in_state_};
  if (auto next = current_->next(tick)) {
    double heading_change =
        state() == StateId::Skill ? static_cast<RunningJump&>(*current_).heading_change() : 0.0;
    switch_to(*next, view);
    if (*next == StateId::Locomotion) static_cast<Locomotion&>(*current_).add_heading_correction(-heading_change);
    tick.time_in_state = 0;
  }
  // A requested skill starts when a trot pair has just touched down: all four feet are then
  // on or near the ground.
  if (pending_skill_ != Skill::None && state() == StateId::Locomotion &&
      static_cast<Locomotion&>(*current_).touched_down()) {
    auto& jump = static_cast<RunningJump&>(state_for(StateId::Skill));
    jump.set_target_height(pending_height_);
    std::array<bool, kNumLegs> push_legs{};
    auto phase = current_->stance_phase();
    for (int leg = 0; leg < kNumLegs; ++leg) push_legs[leg] = phase[leg] >= 0 && phase[leg] < 0.5;
    jump.set_push_legs(push_legs);
    active_skill_ = pending_skill_;
    pending_skill_ = Skill::None;
    switch_to(StateId::Skill, view);
    tick.time_in_state = 0;
  }
  JointTargets targets = current_->run(tick);
  time_in_state_ += dt_;
  return targets;
}

std::string Policy::request_skill(Skill skill, double height) {
  if (!skill_available(skill)) return "this skill is not available yet (Policy II: the running jump only)";
  if (state() == StateId::Skill || pending_skill_ != Skill::None) return "a skill is already running";
  if (state() != StateId::Locomotion) return std::string("skills start from locomotion; the robot is in ") + state_name();
  const auto& range = config_.jump.height_range;
  if (!(height >= range[0] && height <= range[1]))
    return "target height " + std::to_string(height) + " m is outside [" + std::to_string(range[0]) + ", " +
           std::to_string(range[1]) + "]";
  pending_skill_ = skill;
  pending_height_ = height;
  return "";
}

bool Policy::jump_signal() const {
  if (pending_skill_ != Skill::None) return true;
  return state() == StateId::Skill && static_cast<const RunningJump&>(*current_).jump_signal();
}

const char* Policy::skill_phase() const {
  if (state() != StateId::Skill) return pending_skill_ != Skill::None ? "pending" : "";
  return static_cast<const RunningJump&>(*current_).phase_name();
}

}  // namespace set
