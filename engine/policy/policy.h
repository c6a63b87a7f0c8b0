#pragma once
// The policy: an FSM of controller states (Passive, StandUp, Stand, Locomotion, Recover, and the
// skill slot), with the reset-policy trigger as the one safety check between states.
// Inputs are o, the estimate ô', the IMU extension and the command: never the simulator's truth.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/policy/skill.h"
#include "engine/policy/skill_state.h"

namespace set {

class Policy {
 public:
  explicit Policy(const PolicyConfig& config);
  ~Policy();
  // Moving keeps the states (owned through pointers) where they are: current_ stays valid.
  Policy(Policy&&) noexcept;
  Policy& operator=(Policy&&) noexcept;

  void reset(StateId start = StateId::Locomotion);
  // One control tick (policy rate).
  JointTargets update(const Observation& o, const Privileged& estimate, const ImuExtension& imu,
                      const Command& command);
  // Asks for a skill aiming at height (m, the trunk-CoM apex; nullopt: the skill's default_height);
  // it starts at the next trot touchdown. Returns "" if accepted, else why not.
  std::string request_skill(Skill skill, std::optional<double> height = std::nullopt);
  bool skill_available(Skill skill) const { return skill_state(skill) != nullptr; }
  // The apex targets a skill accepts (m); {0, 0} where the skill is not available.
  std::array<double, 2> height_range(Skill skill) const {
    auto* s = skill_state(skill);
    return s ? s->height_range() : std::array<double, 2>{0, 0};
  }
  // The height a request without one aims at: the middle of the skill's height_range (m).
  double default_height(Skill skill) const { return default_height_in(height_range(skill)); }
  static double default_height_in(const std::array<double, 2>& range) { return 0.5 * (range[0] + range[1]); }
  // The height of the pending or running skill's request (m); 0 when none.
  double requested_height() const { return active_skill() == Skill::None ? 0.0 : pending_height_; }
  Skill active_skill() const { return state() == StateId::Skill ? active_skill_ : pending_skill_; }
  // cmd[4] of o: set by a request, cleared when ĥ reaches the target, at touchdown or after 1 s.
  bool jump_signal() const;
  const char* skill_phase() const;
  // Estimator `none` has no height: the reset trigger then uses orientation alone.
  void set_height_available(bool available) { height_available_ = available; }

  // The yaw rate Locomotion is turning at by the command (ramped; 0 outside Locomotion and
  // while a skill is pending), without any heading correction: the turn a user asked for.
  double commanded_yaw_rate() const;
  StateId state() const { return current_->id(); }
  const char* state_name() const { return set::state_name(state()); }
  std::array<double, kNumLegs> stance_phase() const { return current_->stance_phase(); }
  int reset_triggers() const { return reset_triggers_; }  // since reset()
  bool reset_triggered_this_tick() const { return triggered_now_; }
  // What became of the latest skill, in the policy's words ("backflip landed", "backflip failed
  // in its land phase: ..."); seq counts the reports since reset() (0: none yet).
  struct SkillReport {
    int seq = 0;
    std::string text;
  };
  const SkillReport& skill_report() const { return skill_report_; }
  const PolicyConfig& config() const { return config_; }
  double dt() const { return dt_; }
  void set_dt(double dt) { dt_ = dt; }

 private:
  void switch_to(StateId id, const RobotView& view);
  void report(std::string text);
  FsmState& state_for(StateId id);
  SkillState* skill_state(Skill skill) const;
  SkillState& active() const { return *skill_state(active_skill_); }

  PolicyConfig config_;
  std::array<std::unique_ptr<FsmState>, 5> states_;   // by StateId, all but Skill
  std::vector<std::unique_ptr<SkillState>> skills_;   // by place in the skill table; null: not available
  FsmState* current_ = nullptr;
  double time_in_state_ = 0, tilted_time_ = 0, dt_ = 0.002, pending_time_ = 0;
  bool height_available_ = true, triggered_now_ = false, fresh_ = true;
  StateId pending_start_ = StateId::Locomotion;
  int reset_triggers_ = 0;
  Skill pending_skill_ = Skill::None, active_skill_ = Skill::None;
  double pending_height_ = 0.4;
  SkillReport skill_report_;
  // The skill whose landing began the current Locomotion (None in any other state): a reset
  // trigger within kAfterSkill of it (time_in_state_) is that skill's failure.
  Skill landed_skill_ = Skill::None;
};

}  // namespace set
