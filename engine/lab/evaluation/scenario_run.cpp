#include "engine/lab/evaluation/scenario_run.h"

#include <algorithm>
#include <cmath>

#include "common/random.h"
#include "common/text.h"
#include "engine/lab/evaluation/skill_trials.h"
#include "engine/lab/evaluation/teacher_forced.h"
#include "engine/lab/evaluation/tracking_meter.h"
#include "engine/lab/evaluation/trials.h"
#include "engine/robot/estimator_factory.h"
#include "engine/scenario/scenario_template.h"

namespace set {

namespace {

// One skill request of the scenario, followed from the request to its verdict.
struct SkillWatch {
  double requested_at = 0, landed_at = -1;
  Skill skill = Skill::Jump;
  bool started = false, decided = false;
  double yaw_before = 0;
  double commanded_turn = 0;  // rad the command turned Locomotion by since the request
  SkillOutcome outcome;
  FlipTurnMeter turn{Skill::Jump};
  bool open(double t, const ScenarioTrialWindows& windows) const {
    if (landed_at >= 0) return t <= landed_at + windows.window_after_touchdown;
    return t <= requested_at + windows.window_if_no_touchdown;
  }
};

}  // namespace

Scenario trial_scenario(const nlohmann::json& scenario, const std::string& source, const CommandRange& range,
                        uint64_t seed, int index) {
  nlohmann::json drawn;
  try {
    drawn = draw_scenario_values(scenario, derive_seed("eval-scenario-values", seed, index));
  } catch (const ScenarioTemplateError& e) {
    throw ScenarioError(source + ": " + e.what());
  }
  if (drawn.is_object()) drawn["seed"] = derive_seed("eval-scenario", seed, index);
  return parse_scenario(drawn, range, source);
}

std::vector<Scenario> trial_scenarios(const ScenarioRunSpec& spec) {
  std::vector<Scenario> scripts;
  Policy policy(spec.policy);
  for (int i = 0; i < spec.trials; ++i) {
    scripts.push_back(trial_scenario(spec.scenario, spec.source, spec.policy.command_range, spec.seed, i));
    check_skills(scripts.back(), [&policy](Skill s) { return policy.skill_available(s); });
    if (!scripts.back().event_estimators().empty())
      throw ScenarioError(spec.source +
                          ": estimator events have no place in an evaluation (each run has "
                          "one driver, from --estimators)");
  }
  return scripts;
}

TrialLog run_scenario_trial(const ScenarioRunSpec& spec, const Scenario& script, int index, Trace* trace) {
  EngineConfig engine = spec.engine;
  if (script.randomization) engine.randomization.enabled = *script.randomization;
  Episode episode(engine, spec.policy);
  add_estimators(episode, spec.estimators, engine.root);
  std::vector<std::string> names = spec.estimators;
  if (spec.teacher_forced)
    for (const auto& name : spec.estimators) {
      if (is_builtin_estimator(name)) continue;
      const std::string kind = parse_estimator_name(name).kind;
      if (kind != "set" && kind != "set-tf") continue;
      MadeEstimator made = make_estimator(name, engine.root);
      std::unique_ptr<SetEstimator> set(dynamic_cast<SetEstimator*>(made.estimator.release()));
      if (!set) continue;
      names.push_back(name + "/tf");
      episode.add_estimator(std::make_unique<TeacherForcedSet>(std::move(set), episode.sim(), names.back()));
    }
  const int driver = static_cast<int>(std::find(names.begin(), names.end(), spec.driver) - names.begin());
  if (driver >= static_cast<int>(spec.estimators.size()))
    throw std::invalid_argument("eval: the driver '" + spec.driver + "' is not among the estimators");
  episode.set_driver(driver);
  ScenarioPlayer player(episode, script, names);
  player.reset();

  TrialLog log;
  log.task = spec.task;
  log.driver = spec.driver;
  log.condition = spec.condition;
  log.index = index;
  log.seed = script.seed;
  const DomainSample& domain = episode.sim().domain();
  log.domain = {domain.friction, domain.payload_mass, domain.motor_strength, domain.kp_scale};
  log.estimators.resize(names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    log.estimators[i].name = names[i];
    for (int k = 0; k < 4; ++k) log.estimators[i].histogram[k].limit = k == 0 ? 0.05 : 1.0;  // m, m/s
  }
  if (trace) trace->names = names;

  const Sim& sim = episode.sim();
  const TrialRules& rules = trial_rules(engine.root);
  const ScenarioTrialWindows& windows = rules.scenario;
  const double h_walk = spec.policy.stand.h_walk, dt = episode.policy().dt();
  TrackingMeter meter(stride_ticks(spec.policy.locomotion, engine.sim.estimator_hz));
  auto requests = script.skill_requests();
  log.skill_requests = static_cast<int>(requests.size());
  std::vector<SkillWatch> watches;
  Command last_command = episode.command();
  double changed_at = 0;
  bool triggered_after_fall = false;
  double last_trigger = -1;
  LyingClock lying(rules.fall);
  struct HeldRow {
    double time;
    std::vector<Privileged> estimates;
    std::array<double, 4> truth;
    bool in_window;
  };
  double last_contact = 0;  // scenario time a foot last touched the ground
  std::vector<HeldRow> held;
  // The verdict on a landed skill: verdict_after_landing after its landing, or at the next
  // request if that comes first.
  auto decide = [&](SkillWatch& w) {
    w.decided = true;
    const double heading = wrap_angle(trunk_yaw(sim) - w.yaw_before - w.commanded_turn);
    w.outcome.outcome =
        log.fell ? "fell"
                 : skill_verdict(rules.skill_success, w.skill, episode.policy().state() == StateId::Locomotion,
                                 w.turn.rotation(), heading);
    w.outcome.rotation_deg = w.skill == Skill::Jump ? 0 : w.turn.rotation() * 180 / M_PI;
    w.outcome.heading_deg = std::abs(heading) * 180 / M_PI;
    log.skill_successes += w.outcome.outcome == "success";
  };
  while (player.scenario_time() < script.duration - 0.5 * dt) {
    player.apply_due();
    const double t = player.scenario_time();
    while (watches.size() < requests.size() && requests[watches.size()].first <= t + 1e-9) {
      // A request within the last one's verdict time judges that one now, before it acts.
      for (auto& w : watches)
        if (!w.decided && w.landed_at >= 0) decide(w);
      SkillWatch w;
      w.requested_at = t;
      w.skill = requests[watches.size()].second;
      w.turn = FlipTurnMeter(w.skill);
      w.turn.update(sim, false);
      w.yaw_before = trunk_yaw(sim);
      watches.push_back(w);
    }
    const Command& c = episode.command();
    if (c.vx != last_command.vx || c.vy != last_command.vy || c.yaw_rate != last_command.yaw_rate) {
      last_command = c;
      changed_at = t;
      meter.restart();
    }
    const double commanded_yaw_rate = episode.policy().commanded_yaw_rate();
    const bool row = episode.tick();
    for (auto& w : watches)
      if (!w.decided) w.commanded_turn += commanded_yaw_rate * dt;
    if (episode.diverged()) {
      log.diverged = true;
      log.failure = "the simulation diverged at " + seconds_text(episode.diverged_at() - player.start_time());
      break;
    }
    for (const auto& fault : episode.estimator_faults())
      if (log.estimators[fault.estimator].faulted_at < 0)
        log.estimators[fault.estimator].faulted_at = fault.time - player.start_time();
    if (episode.driver_faulted()) {
      log.failure = "the driver " + spec.driver + " gave a non-finite estimate at " +
                    seconds_text(log.estimators[driver].faulted_at);
      break;
    }
    const StateId state = episode.policy().state();
    const bool in_skill = state == StateId::Skill;
    bool in_window = false;
    for (auto& w : watches) {
      if (in_skill && !w.started && w.landed_at < 0 && t - w.requested_at < windows.window_if_no_touchdown)
        w.started = true;
      w.turn.update(sim, w.started && in_skill && !w.decided);  // through the landing too
      if (w.started && in_skill && w.landed_at < 0) {
        w.outcome.apex_m = std::max(w.outcome.apex_m, sim.truth().h);
        w.outcome.trunk_contact |= sim.trunk_touches_floor();
      }
      if (w.started && w.landed_at < 0 && (!in_skill || std::string(episode.policy().skill_phase()) == "land"))
        w.landed_at = t;
      in_window |= w.open(t, windows);
      if (!w.decided && w.landed_at >= 0 && t >= w.landed_at + rules.skill_success.verdict_after_landing) decide(w);
    }
    // A fall is lying on the ground (FallRule, as in the fall-recovery trials): a flip or a
    // roll that lands on the feet is not one.
    if (lying.update(!in_skill && is_lying(sim, rules.fall), t) && !log.fell) {
      log.fell = true;
      log.fell_at = lying.since;
      // The trigger (tilt held 0.1 s) may come before the robot has lain still long enough.
      if (last_trigger >= 0 && log.fell_at - last_trigger <= windows.trigger_before_fall) triggered_after_fall = true;
    }
    if (row) {
      const TelemetryRow& r = episode.last_row();
      if (r.reset_triggered) {
        last_trigger = t;
        ++log.reset_triggers;
        if (r.truth.h > h_walk) ++log.false_resets;
        if (log.fell && t - log.fell_at <= windows.reset_within) triggered_after_fall = true;
      }
      const auto truth = r.truth.as_array();
      // Ticks while lying are held back: scored if the robot gets up in time, dropped if
      // that turns out to be the fall (the fall began when it started lying).
      if (!log.fell) {
        held.push_back({t, r.estimates, truth, in_window});
        if (lying.since < 0) {
          for (const auto& h : held)
            for (size_t i = 0; i < names.size(); ++i) {
              auto& e = log.estimators[i];
              if (e.faulted_at >= 0 && h.time >= e.faulted_at) continue;  // a held output is no estimate
              const auto estimate = h.estimates[i].as_array();
              e.whole.add(estimate, h.truth);
              if (h.in_window) e.window.add(estimate, h.truth);
              for (int k = 0; k < 4; ++k) e.histogram[k].add(estimate[k] - h.truth[k]);
            }
          held.clear();
        }
      }
      for (bool contact : r.contacts) last_contact = contact ? t : last_contact;
      meter.add(sim, c, !log.fell && state == StateId::Locomotion && !in_window && t - changed_at >= 1.0);
      if (trace) {
        trace->time.push_back(t);
        trace->truth.push_back(truth);
        std::vector<std::array<double, 4>> estimates;
        for (const auto& e : r.estimates) estimates.push_back(e.as_array());
        trace->estimates.push_back(estimates);
        trace->in_window.push_back(in_window);
        trace->fallen.push_back(log.fell);
      }
    }
    if (log.fell && !log.stood_up && t - log.fell_at <= rules.fall.stand_within && is_back_on_feet(episode, rules.fall))
      log.stood_up = true;
  }
  for (auto& w : watches) {
    log.skill_started += w.started;
    if (!w.decided)
      w.outcome.outcome = !w.started        ? "not started"
                          : w.landed_at < 0 ? "no landing"
                          : log.fell        ? "fell"
                                            : "no verdict";
    w.outcome.requested_at = w.requested_at;
    log.skill_outcomes.push_back(w.outcome);
  }
  for (size_t i = watches.size(); i < requests.size(); ++i)  // the trial ended before the request
    log.skill_outcomes.push_back({requests[i].first, "not started", 0, 0});
  if (!log.fell && log.failure.empty() && player.scenario_time() - last_contact > windows.airborne_at_end)
    log.failure = "off the ground for the last " + seconds_text(player.scenario_time() - last_contact) +
                  " of the scenario";
  log.missed_reset = log.fell && !triggered_after_fall && player.scenario_time() - log.fell_at >= windows.reset_within;
  log.tracking_sum = meter.squared_sums();
  log.tracking_ticks = meter.count();
  return log;
}

std::vector<TrialLog> run_scenario_trials(const ScenarioRunSpec& spec, int threads, ProgressBar* progress) {
  const auto scripts = trial_scenarios(spec);
  const std::vector<int> mine = spec.shard.items(static_cast<int>(scripts.size()));
  std::vector<TrialLog> logs(mine.size());
  parallel_for(static_cast<int>(mine.size()), threads, [&](int j) {
    logs[j] = run_scenario_trial(spec, scripts[mine[j]], mine[j]);
    if (progress) progress->advance(1, spec.task + " / " + spec.driver);
  });
  return logs;
}

}  // namespace set
