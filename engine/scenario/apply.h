#pragma once
// The one place a request changes an episode: the live session, `record`, `eval --scenario`, the
// paper suite and `collect` all apply requests through this function, so each reports the same outcome
// (applied, clamped or refused, with the policy's reason) for the same request.
#include <string>
#include <vector>

#include "engine/robot/episode.h"
#include "engine/scenario/request.h"

namespace set {

enum class Outcome { Applied, Clamped, Refused };

struct Applied {
  Outcome outcome = Outcome::Applied;
  std::string text;    // for overlays: "command vx 1.00 vy 0.00 yaw 0.00", "push 1.5 m/s left", "jump refused: ..."
  std::string reason;  // what was clamped, or why it was refused; "" when applied as asked
  Request effective;   // as applied: a skill with its height filled in, an estimator by its loaded name
};

// Applies the request to the episode now (at a tick boundary). estimator_names: the episode's
// estimators in order, as they were loaded ("set" also finds "set:all", see index_of_estimator).
Applied apply(Episode& episode, const Request& request, const std::vector<std::string>& estimator_names);

}  // namespace set
