#include "engine/scenario/player.h"

#include <cstdio>

#include "engine/robot/estimator_factory.h"

namespace set {

ScenarioPlayer::ScenarioPlayer(Episode& episode, const Scenario& scenario, std::vector<std::string> names,
                               PlayOptions options)
    : episode_(episode), scenario_(scenario), names_(std::move(names)), options_(std::move(options)) {
  if (!options_.check) return;
  check_skills(scenario_, [&episode](Skill s) { return episode.policy().skill_available(s); });
  for (size_t k = 0; k < scenario_.events.size(); ++k)
    if (auto* r = std::get_if<EstimatorRequest>(&scenario_.events[k].request); r && index_of_estimator(names_, r->name) < 0)
      throw ScenarioError(scenario_.source + ": events[" + std::to_string(k) + "].name: estimator '" + r->name +
                          "' is not loaded in this recording (in an estimator event)");
}

void ScenarioPlayer::reset(std::optional<uint64_t> seed_override) {
  episode_.reset(seed_override.value_or(scenario_.seed), scenario_.pose, scenario_.start);
  start_time_ = episode_.sim().time();
  next_ = 0;
  awaiting_landing_ = false;
  landed_at_ = -1;
  last_event_.clear();
  last_event_time_ = -1;
  refusals_.clear();
}

double ScenarioPlayer::scenario_time() const { return episode_.sim().time() - start_time_; }

void ScenarioPlayer::apply_due() {
  const double t = scenario_time();
  const Policy& policy = episode_.policy();
  if (awaiting_landing_ && policy.state() == StateId::Locomotion && policy.active_skill() == Skill::None) {
    awaiting_landing_ = false;
    landed_at_ = t;
  }
  auto due = [&](const TimedRequest& e) {
    if (!e.after_landing) return e.t <= t + 1e-9;
    return !awaiting_landing_ && landed_at_ >= 0 && landed_at_ + *e.after_landing <= t + 1e-9;
  };
  while (next_ < scenario_.events.size() && due(scenario_.events[next_])) {
    const Request& request = scenario_.events[next_++].request;
    Applied a = apply(episode_, request, names_);
    if (std::holds_alternative<SkillRequest>(request)) {
      awaiting_landing_ = a.outcome != Outcome::Refused;
      landed_at_ = t;
    }
    if (a.outcome == Outcome::Clamped) {
      refusals_.push_back("t " + std::to_string(t) + " s: command: " + a.reason);
    } else if (a.outcome == Outcome::Refused) {
      char when[32];
      std::snprintf(when, sizeof when, "t %.2f s: ", t);
      const std::string what = std::holds_alternative<SkillRequest>(request)
                                   ? skill_name(std::get<SkillRequest>(request).skill)
                                   : std::string("estimator");
      refusals_.push_back(when + what + ": " + a.reason);
    }
    last_event_ = a.text;
    last_event_time_ = t;
    if (options_.on_applied) options_.on_applied(request, a);
  }
}

std::vector<TelemetryRow> ScenarioPlayer::advance_to(double t) {
  std::vector<TelemetryRow> rows;
  const double dt = episode_.policy().dt();
  // The first tick boundary at or after t (half a tick of slack against rounding).
  while (scenario_time() < t - 0.5 * dt) {
    apply_due();
    if (episode_.tick()) rows.push_back(episode_.last_row());
  }
  apply_due();
  return rows;
}

}  // namespace set
