#include "engine/policy/policy.h"

#include "engine/policy/locomotion.h"
#include "engine/policy/passive.h"
#include "engine/policy/recover.h"
#include "engine/policy/stand.h"
#include "engine/policy/stand_up.h"

namespace set {

Policy::Policy(const PolicyConfig& config) : config_(config) {
  states_[static_cast<int>(StateId::Passive)] = std::make_unique<Passive>();
  states_[static_cast<int>(StateId::StandUp)] = std::make_unique<StandUp>(config);
  states_[static_cast<int>(StateId::Stand)] = std::make_unique<Stand>(config);
  states_[static_cast<int>(StateId::Locomotion)] = std::make_unique<Locomotion>(config);
  states_[static_cast<int>(StateId::Recover)] = std::make_unique<Recover>(config.recover);
  // StateId::Skill: the jump skills plug in here (Policy II).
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
  if (can_trigger && tilted_time_ >= config_.stand.reset_hold_time) {
    triggered_now_ = true;
    ++reset_triggers_;
    tilted_time_ = 0;
    switch_to(StateId::Recover, view);
  }
  PolicyTick tick{view, command, imu, dt_, time_in_state_};
  if (auto next = current_->next(tick)) {
    switch_to(*next, view);
    tick.time_in_state = 0;
  }
  JointTargets targets = current_->run(tick);
  time_in_state_ += dt_;
  return targets;
}

}  // namespace set
