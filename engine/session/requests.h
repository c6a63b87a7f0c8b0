#pragma once
// What a client may ask of a live session, checked before it is queued: every check names the
// field and the allowed range. Also the scenario file's events, which are the same requests.
#include <array>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "engine/perturbation.h"
#include "engine/policy/command.h"

namespace set::session {

// A request that is well-formed but cannot be served by what this session has (a skill the
// policy does not have yet, an estimator without weights). The server answers 409.
struct Unavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class PushKind { VelocityChange, Force };

struct PushRequest {
  PushKind kind = PushKind::VelocityChange;
  double magnitude = 0.5;                    // m/s (velocity change) or N (force)
  std::array<double, 3> direction{1, 0, 0};  // heading frame: x forward, y left, z up (yaw only)
  double duration = 0.1;                     // s
  bool world_frame = false;                  // direction in world axes instead (a drag on the video)
};
}  // namespace set::session
namespace set {
class Sim;  // engine/sim.h
}  // namespace set
namespace set::session {
// The engine Push for a request, starting now: heading-frame directions are turned by the trunk's
// current yaw; a velocity change becomes the force that gives the whole robot that Δv.
Push to_engine_push(const PushRequest& request, const Sim& sim);
// front | back | left | right | up | down, in the heading frame; nullopt for any other name.
std::optional<std::array<double, 3>> named_push_direction(const std::string& name);

// Limits every request is checked against (the server reports them in its errors).
struct Limits {
  static constexpr double kSpeedMin = 0.1, kSpeedMax = 2.0;
  static constexpr double kPushDvMax = 3.0;                                 // m/s
  static constexpr double kPushForceMax = 400.0;                            // N
  static constexpr double kPushDurationMin = 0.01, kPushDurationMax = 1.0;  // s
  static constexpr double kJumpHeightMin = 0.2, kJumpHeightMax = 1.0;       // m, trunk-CoM apex
  static constexpr int kStepTicksMax = 5000;
};

const char* skill_name(Skill skill);  // jump | backflip | sideflip
std::optional<Skill> skill_from_name(const std::string& name);

struct CommandRequest {
  Command command;
};
struct SkillReq {
  Skill skill;
  double height;
};  // height < 0: keep the current target
struct PushReq {
  PushRequest push;
};
struct EstimatorRequest {
  int index;
};
struct PauseRequest {
  bool paused;
};
struct StepRequest {
  int ticks;
};
struct SpeedRequest {
  double speed;
};
struct ResetRequest {
  uint64_t seed;
};
struct ScenarioRequest {
  uint64_t seed = 0;
  std::vector<nlohmann::json> events;  // checked, sorted by "t"
  std::optional<int> driver;
};
using Request = std::variant<CommandRequest, SkillReq, PushReq, EstimatorRequest, PauseRequest, StepRequest,
                             SpeedRequest, ResetRequest, ScenarioRequest>;

// The estimator's index by name, or -1.
using EstimatorLookup = std::function<int(const std::string& name)>;

// Throws std::invalid_argument "<where>vx: ..." when a value is not finite or is out of range.
CommandRequest make_command_request(double vx, double vy, double yaw_rate, const CommandRange& range,
                                    const std::string& where);
// Checks magnitude, duration and direction (non-zero, finite) and normalizes the direction.
PushRequest validated_push(PushRequest push, const std::string& where);
// One scenario event ({"t", "type": command|jump|push|estimator, ...}) as a request.
Request request_from_event(const nlohmann::json& event, const CommandRange& range, const EstimatorLookup& estimator,
                           const std::string& where = "");
// A whole scenario file: {"seed", "estimator"?, "events": [...]} plus descriptive keys.
ScenarioRequest parse_scenario(const nlohmann::json& scenario, const CommandRange& range,
                               const EstimatorLookup& estimator, const std::function<bool(Skill)>& skill_available);

}  // namespace set::session
