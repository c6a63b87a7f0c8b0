#pragma once
// What a user may ask of a running episode — a command, a skill, a push, a change of driving
// estimator — as typed values, checked when they are made: every check names the field and the
// allowed range. The live session, scenario files, `record`, `eval` and the paper suite all speak
// these (engine/scenario/scenario.h holds them in time; engine/scenario/apply.h applies them).
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>

#include "engine/policy/command.h"
#include "engine/policy/skill.h"
#include "engine/robot/perturbation.h"

namespace set {

class Sim;  // engine/robot/sim.h

// A request that is well-formed but cannot be served by what this session has (a skill the
// policy does not have, an estimator without weights). The server answers 409.
struct Unavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Limits every request is checked against (the server reports them in its errors).
struct Limits {
  static constexpr double kSpeedMin = 0.1, kSpeedMax = 2.0;
  static constexpr double kPushDvMax = 3.0;                                 // m/s
  static constexpr double kPushForceMax = 400.0;                            // N
  static constexpr double kPushDurationMin = 0.01, kPushDurationMax = 1.0;  // s
  // The impulse (|force| × duration) of one push, and of all the pushes under way at once when one
  // is applied: about 7 m/s on the 8.5 kg robot, room for the shoves that knock it over (250 N for
  // 0.2 s) but not for a throw (400 N for 1 s sends it some 90 m).
  static constexpr double kPushImpulseMax = 60.0;  // N·s
  static constexpr double kJumpHeightMin = 0.2, kJumpHeightMax = 1.0;       // m, trunk-CoM apex
  static constexpr int kStepTicksMax = 5000;
};

struct CommandRequest {
  Command command;  // vx, vy, yaw_rate
  // m, cmd[3] of o until the next accepted skill request (a skill aims at its own request's
  // height, not at this one); nullopt: as the episode has it.
  std::optional<double> jump_height;
};

struct SkillRequest {
  Skill skill = Skill::Jump;
  double height = -1;  // m, the apex target; < 0: the skill's default (Policy::default_height)
};

enum class PushKind { VelocityChange, Force };

struct PushRequest {
  PushKind kind = PushKind::VelocityChange;
  double magnitude = 0.5;                    // m/s (velocity change) or N (force)
  std::array<double, 3> direction{1, 0, 0};  // heading frame: x forward, y left, z up (yaw only)
  double duration = 0.1;                     // s
  bool world_frame = false;                  // direction in world axes instead (a drag on the video)
};

struct EstimatorRequest {
  std::string name;  // as the user gave it; resolved against the loaded names when applied
};

using Request = std::variant<CommandRequest, SkillRequest, PushRequest, EstimatorRequest>;

// front | back | left | right | up | down, in the heading frame; nullopt for any other name.
std::optional<std::array<double, 3>> named_push_direction(const std::string& name);

// Throws std::invalid_argument "<where>vx: ..." when a value is not finite or is out of range.
CommandRequest make_command_request(double vx, double vy, double yaw_rate, const CommandRange& range,
                                    const std::string& where = "");
// Checks magnitude, duration and direction (non-zero, finite) and normalizes the direction.
PushRequest validated_push(PushRequest push, const std::string& where = "");
// Throws std::invalid_argument "<where>height: ..." outside the jump-height limits; no height
// aims at the skill's default height. Each skill's own range is checked when it is applied.
SkillRequest make_skill_request(Skill skill, std::optional<double> height, const std::string& where = "");

// One event's request from its JSON ({"type": command|jump|push|estimator, ...}; "t" and
// "after_landing" are allowed and ignored here). Throws std::invalid_argument "<where>field: ..." naming the field.
Request request_from_json(const nlohmann::json& event, const CommandRange& range, const std::string& where = "");
// The JSON fields of a request, without "t": what request_from_json reads back to the same request.
nlohmann::json to_json(const Request& request);

// The engine Push for a request, starting now: heading-frame directions are turned by the trunk's
// current yaw; a velocity change becomes the force that gives the whole robot that Δv.
Push to_engine_push(const PushRequest& request, const Sim& sim);

}  // namespace set
