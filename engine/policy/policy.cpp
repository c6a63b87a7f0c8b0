#include "engine/policy/policy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/text.h"
#include "engine/policy/learned_locomotion.h"
#include "engine/policy/locomotion.h"
#include "engine/policy/passive.h"
#include "engine/policy/recover.h"
#include "engine/policy/skill_table.h"
#include "engine/policy/stand.h"
#include "engine/policy/stand_up.h"

namespace set {

namespace {
// A reset trigger this soon after a skill handed back to Locomotion is that skill's failure.
constexpr double kAfterSkill = 2.0;  // s
}  // namespace

Policy::Policy(const PolicyConfig& config) : config_(config) {
  states_[static_cast<int>(StateId::Passive)] = std::make_unique<Passive>();
  states_[static_cast<int>(StateId::StandUp)] = std::make_unique<StandUp>(config);
  states_[static_cast<int>(StateId::Stand)] = std::make_unique<Stand>(config);
  states_[static_cast<int>(StateId::Recover)] = std::make_unique<Recover>(config.recover);
  if (config.learned_walk) {  // a learned walking policy in Locomotion's place: no skills start from it
    states_[static_cast<int>(StateId::Locomotion)] = std::make_unique<LearnedLocomotion>(config, *config.learned_walk);
  } else {
    states_[static_cast<int>(StateId::Locomotion)] = std::make_unique<Locomotion>(config);
    // StateId::Skill: the skill slot, holding whichever skill runs.
    for (Skill skill : all_skills()) skills_.push_back(skill_entry(skill).make_state(config));
  }
  reset();
}

Policy::~Policy() = default;
Policy::Policy(Policy&&) noexcept = default;
Policy& Policy::operator=(Policy&&) noexcept = default;

FsmState& Policy::state_for(StateId id) {
  if (id == StateId::Skill) return active();
  return *states_[static_cast<int>(id)];
}

SkillState* Policy::skill_state(Skill skill) const {
  const int i = skill.index();
  return i >= 0 && i < static_cast<int>(skills_.size()) ? skills_[i].get() : nullptr;
}

void Policy::reset(StateId start) {
  current_ = &state_for(start);
  pending_start_ = start;
  fresh_ = true;
  time_in_state_ = tilted_time_ = 0;
  reset_triggers_ = 0;
  triggered_now_ = false;
  pending_skill_ = active_skill_ = landed_skill_ = Skill::None;
  skill_report_ = SkillReport{};
}

void Policy::report(std::string text) {
  ++skill_report_.seq;
  skill_report_.text = std::move(text);
}

void Policy::switch_to(StateId id, const RobotView& view) {
  landed_skill_ = state() == StateId::Skill && id == StateId::Locomotion ? active_skill_ : Skill::None;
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
  if (state() == StateId::Skill && active().masks_reset_trigger()) tilted_time_ = 0;
  if (can_trigger && tilted_time_ >= config_.stand.reset_hold_time) {
    const char* why = "the trunk stayed tilted past the reset threshold; the reset policy stands the robot up";
    if (state() == StateId::Skill)
      report(std::string(skill_name(active_skill_)) + " failed in its " + active().phase_name() + " phase: " + why);
    else if (pending_skill_ != Skill::None)
      report(std::string(skill_name(pending_skill_)) + " dropped before it started: " + why);
    else if (landed_skill_ != Skill::None && time_in_state_ < kAfterSkill)
      report(std::string(skill_name(landed_skill_)) + " failed " + seconds_text(time_in_state_) +
             " after landing: " + why);
    pending_skill_ = Skill::None;
    triggered_now_ = true;
    ++reset_triggers_;
    tilted_time_ = 0;
    switch_to(StateId::Recover, view);
  }
  // A pending skill with an approach slows the trot first (for a flip: straight ahead, no turning).
  Command effective = command;
  const std::optional<SkillApproach> approach =
      pending_skill_ != Skill::None ? skill_state(pending_skill_)->approach() : std::nullopt;
  bool slowing = false;
  if (approach) {
    effective.vx = std::clamp(command.vx, -approach->max_speed, approach->max_speed);
    if (approach->straight) effective.vy = effective.yaw_rate = 0;
    slowing = approach->straight || effective.vx != command.vx;
  }
  pending_time_ = pending_skill_ != Skill::None ? pending_time_ + dt_ : 0;
  PolicyTick tick{view, effective, imu, dt_, time_in_state_, o, estimate};
  if (auto next = current_->next(tick)) {
    const bool landed = state() == StateId::Skill && *next == StateId::Locomotion;
    const double heading_change = landed ? active().heading_change() : 0.0;
    if (landed)
      report(std::string(skill_name(active_skill_)) + " landed; turning back " +
             std::to_string(static_cast<int>(std::lround(heading_change * 180 / M_PI))) + "° to the heading before it");
    switch_to(*next, view);
    if (landed) static_cast<Locomotion&>(*current_).add_heading_correction(-heading_change);
    tick.time_in_state = 0;
  }
  // A requested skill starts when a trot pair has just touched down: all four feet are then
  // on or near the ground. Asked for while Locomotion still turns back the heading the last skill
  // changed, it waits until that is done.
  const bool slowed = !slowing || std::abs(view.velocity.x() - effective.vx) < 0.15 || pending_time_ > 2.0;
  if (pending_skill_ != Skill::None && state() == StateId::Locomotion && slowed &&
      std::abs(static_cast<Locomotion&>(*current_).heading_correction()) < Locomotion::kTurnedBack &&
      static_cast<Locomotion&>(*current_).touched_down()) {
    active_skill_ = pending_skill_;
    pending_skill_ = Skill::None;
    SkillState& skill = active();
    skill.set_target_height(pending_height_);
    std::array<bool, kNumLegs> push_legs{};
    auto phase = current_->stance_phase();
    for (int leg = 0; leg < kNumLegs; ++leg) push_legs[leg] = phase[leg] >= 0 && phase[leg] < 0.5;
    skill.set_push_legs(push_legs);
    switch_to(StateId::Skill, view);
    tick.time_in_state = 0;
  }
  JointTargets targets = current_->run(tick);
  time_in_state_ += dt_;
  return targets;
}

std::string Policy::request_skill(Skill skill, std::optional<double> requested) {
  if (!skill_available(skill) && config_.learned_walk)
    return std::string("skill '") + skill_name(skill) + "' is not available: the learned walking policy has no skills";
  if (!skill_available(skill)) {
    const std::string name = skill_name(skill);
    return "skill '" + name + "' is not available: this policy has no configs/skills/" + name + ".json";
  }
  if (state() == StateId::Skill || pending_skill_ != Skill::None) return "a skill is already running";
  if (state() != StateId::Locomotion) return std::string("skills start from locomotion; the robot is in ") + state_name();
  const auto range = skill_state(skill)->height_range();
  const double height = requested.value_or(default_height(skill));
  if (!(height >= range[0] && height <= range[1])) {
    char text[160];
    std::snprintf(text, sizeof text, "target height %.3g m is outside %s's range [%.3g, %.3g] m", height,
                  skill_name(skill), range[0], range[1]);
    return text;
  }
  pending_skill_ = skill;
  pending_height_ = height;
  return "";
}

double Policy::commanded_yaw_rate() const {
  if (state() != StateId::Locomotion) return 0;
  if (config_.learned_walk) return static_cast<const LearnedLocomotion&>(*current_).command().yaw_rate;
  return static_cast<const Locomotion&>(*current_).smoothed_command().yaw_rate;
}

bool Policy::jump_signal() const {
  if (pending_skill_ != Skill::None) return true;
  return state() == StateId::Skill && active().jump_signal();
}

const char* Policy::skill_phase() const {
  if (state() != StateId::Skill) return pending_skill_ != Skill::None ? "pending" : "";
  return active().phase_name();
}

}  // namespace set
