#include "engine/lab/evaluation/scenario_run.h"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "common/random.h"
#include "common/text.h"
#include "engine/lab/evaluation/skill_trials.h"
#include "engine/lab/evaluation/teacher_forced.h"
#include "engine/lab/evaluation/tracking_meter.h"
#include "engine/lab/evaluation/trials.h"
#include "engine/policy/skill_table.h"
#include "engine/robot/estimator_factory.h"
#include "estimator/registry/registry.h"
#include "engine/scenario/scenario_template.h"

namespace set {

namespace {

// One skill request of the scenario, followed from the request to its verdict.
struct SkillWatch {
  double requested_at = 0, landed_at = -1;
  Skill skill = Skill::Jump;
  bool started = false, decided = false;
  double yaw_before = 0;
  double commanded_turn = 0;  // rad the command turned Locomotion by since the skill started
  SkillOutcome outcome;
  FlipTurnMeter turn{Skill::Jump};
  TakeoffContactMeter contact;
  bool open(double t, const ScenarioTrialWindows& windows) const {
    if (landed_at >= 0) return t <= landed_at + windows.window_after_touchdown;
    return t <= requested_at + windows.window_if_no_touchdown;
  }
};

// A telemetry row held back while the robot lies on the ground.
struct HeldRow {
  double time;
  std::vector<Privileged> estimates;
  std::array<double, 4> truth;
  bool in_window;
};

// One trial of a scenario run, from the episode's setup to its log: run() plays the scenario
// tick by tick, each step named after what it follows.
class ScenarioTrial {
 public:
  ScenarioTrial(const ScenarioRunSpec& spec, const Scenario& script, int index, Trace* trace)
      : spec_(spec),
        script_(script),
        trace_(trace),
        engine_(trial_engine(spec, script)),
        episode_(engine_, spec.policy),
        names_(add_trial_estimators()),
        driver_(set_trial_driver()),
        player_(episode_, script, names_,
                PlayOptions{true, [this](const Request& r, const Applied&) { on_applied(r); }}),
        sim_(episode_.sim()),
        rules_(trial_rules(engine_.root)),
        windows_(rules_.scenario),
        h_walk_(spec.policy.stand.h_walk),
        dt_(episode_.policy().dt()),
        meter_(stride_ticks(spec.policy.locomotion, engine_.sim.estimator_hz)),
        requests_(script.skill_requests()),
        lying_(rules_.fall) {
    player_.reset();
    open_log(index);
    last_command_ = episode_.command();
  }

  TrialLog run() {
    while (player_.scenario_time() < script_.duration - 0.5 * dt_)
      if (!step()) break;
    finish();
    return std::move(log_);
  }

 private:
  static EngineConfig trial_engine(const ScenarioRunSpec& spec, const Scenario& script) {
    EngineConfig engine = spec.engine;
    if (script.randomization) engine.randomization.enabled = *script.randomization;
    return engine;
  }

  // The spec's estimators, then (teacher-forced runs) a "NAME/tf" twin of each that feeds back.
  std::vector<std::string> add_trial_estimators() {
    add_estimators(episode_, spec_.estimators, engine_.root);
    std::vector<std::string> names = spec_.estimators;
    if (spec_.teacher_forced)
      for (const auto& name : spec_.estimators) {
        if (is_builtin_estimator(name)) continue;
        const EstimatorKind* kind = find_estimator_kind(parse_estimator_name(name).kind);
        if (!kind || !kind->feeds_back) continue;
        MadeEstimator made = make_estimator(name, engine_.root);
        if (!made.estimator->teacher_forcing()) continue;
        names.push_back(name + "/tf");
        episode_.add_estimator(
            std::make_unique<TeacherForcedEstimator>(std::move(made.estimator), episode_.sim(), names.back()));
      }
    return names;
  }

  int set_trial_driver() {
    const int driver = static_cast<int>(std::find(names_.begin(), names_.end(), spec_.driver) - names_.begin());
    if (driver >= static_cast<int>(spec_.estimators.size()))
      throw std::invalid_argument("eval: the driver '" + spec_.driver + "' is not among the estimators");
    episode_.set_driver(driver);
    return driver;
  }

  void open_log(int index) {
    log_.task = spec_.task;
    log_.driver = spec_.driver;
    log_.condition = spec_.condition;
    log_.index = index;
    log_.seed = script_.seed;
    const DomainSample& domain = episode_.sim().domain();
    log_.domain = {domain.friction, domain.payload_mass, domain.motor_strength, domain.kp_scale};
    log_.estimators.resize(names_.size());
    for (size_t i = 0; i < names_.size(); ++i) {
      log_.estimators[i].name = names_[i];
      for (int k = 0; k < 4; ++k) log_.estimators[i].histogram[k].limit = k == 0 ? 0.05 : 1.0;  // m, m/s
    }
    if (trace_) trace_->names = names_;
    log_.skill_requests = static_cast<int>(requests_.size());
  }

  // One tick of the scenario; false when the trial ends here (divergence, driver fault).
  bool step() {
    player_.apply_due();
    const double t = player_.scenario_time();
    note_command(t);
    const double commanded_yaw_rate = episode_.policy().commanded_yaw_rate();
    const bool row = episode_.tick();
    for (auto& w : watches_)
      if (!w.decided) w.commanded_turn += commanded_yaw_rate * dt_;
    if (ended_by_failure()) return false;
    const StateId state = episode_.policy().state();
    const bool in_skill = state == StateId::Skill;
    const bool in_window = watch_skills(t, in_skill);
    note_fall(t, in_skill);
    if (row) score_row(t, state, in_window);
    if (log_.fell && !log_.stood_up && t - log_.fell_at <= rules_.fall.stand_within &&
        is_back_on_feet(episode_, rules_.fall))
      log_.stood_up = true;
    return true;
  }

  // Every skill request the player applies (or refuses) is followed from then on.
  void on_applied(const Request& request) {
    const auto* skill = std::get_if<SkillRequest>(&request);
    if (!skill) return;
    SkillWatch w;
    w.requested_at = player_.scenario_time();
    w.skill = skill->skill;
    w.turn = FlipTurnMeter(w.skill);
    w.turn.update(sim_, false);
    w.yaw_before = trunk_yaw(sim_);
    watches_.push_back(w);
  }

  void note_command(double t) {
    const Command& c = episode_.command();
    if (c.vx != last_command_.vx || c.vy != last_command_.vy || c.yaw_rate != last_command_.yaw_rate) {
      last_command_ = c;
      changed_at_ = t;
      meter_.restart();
    }
  }

  // Notes a divergence or the estimators' faults after a tick; true when that ends the trial.
  bool ended_by_failure() {
    if (episode_.diverged()) {
      log_.diverged = true;
      log_.failure = "the simulation diverged at " + seconds_text(episode_.diverged_at() - player_.start_time());
      return true;
    }
    for (const auto& fault : episode_.estimator_faults())
      if (log_.estimators[fault.estimator].faulted_at < 0)
        log_.estimators[fault.estimator].faulted_at = fault.time - player_.start_time();
    if (episode_.driver_faulted()) {
      log_.failure = "the driver " + spec_.driver + " gave a non-finite estimate at " +
                     seconds_text(log_.estimators[driver_].faulted_at);
      return true;
    }
    return false;
  }

  // A pending request whose skill the policy runs from this tick on (within its window).
  bool starts_now(const SkillWatch& w, double t, bool in_skill) const {
    return in_skill && !w.started && w.landed_at < 0 && t - w.requested_at < windows_.window_if_no_touchdown;
  }

  // Follows every skill request through the tick; true while any of their windows is open.
  bool watch_skills(double t, bool in_skill) {
    // A skill starting within the last one's verdict time judges that one now, as it starts.
    if (std::any_of(watches_.begin(), watches_.end(), [&](const SkillWatch& w) { return starts_now(w, t, in_skill); }))
      for (auto& w : watches_)
        if (!w.decided && w.landed_at >= 0) decide(w, true);
    const char* phase = episode_.policy().skill_phase();
    bool in_window = false;
    for (auto& w : watches_) {
      if (starts_now(w, t, in_skill)) {
        // The heading counts from the start: a pending skill waits for Locomotion to turn back the
        // last skill's heading change, which is that skill's, not this one's.
        w.started = true;
        w.yaw_before = trunk_yaw(sim_);
        w.commanded_turn = 0;
      }
      w.turn.update(sim_, w.started && in_skill && !w.decided);  // through the landing too
      if (w.started && !w.decided) {
        w.contact.update(sim_, in_skill, phase);
        w.outcome.trunk_contact = w.contact.touched();
        w.outcome.flight_s = w.contact.flight_time();
      }
      if (w.started && in_skill && w.landed_at < 0) w.outcome.apex_m = std::max(w.outcome.apex_m, sim_.truth().h);
      if (w.started && w.landed_at < 0 && (!in_skill || std::string_view(phase) == "land"))
        w.landed_at = t;
      in_window |= w.open(t, windows_);
      if (!w.decided && w.landed_at >= 0 && t >= w.landed_at + rules_.skill_success.verdict_after_landing) decide(w);
    }
    return in_window;
  }

  // The verdict on a landed skill: verdict_after_landing after its landing, or as the next skill
  // starts if that comes first (next_started: it started from Locomotion this tick).
  void decide(SkillWatch& w, bool next_started = false) {
    w.decided = true;
    const double heading = wrap_angle(trunk_yaw(sim_) - w.yaw_before - w.commanded_turn);
    const bool in_locomotion = next_started || episode_.policy().state() == StateId::Locomotion;
    w.outcome.outcome = log_.fell ? "fell"
                                  : skill_verdict(rules_.skill_success, w.skill, in_locomotion, w.turn.rotation(),
                                                  heading, w.outcome.trunk_contact);
    w.outcome.rotation_deg = is_flip(w.skill) ? w.turn.rotation() * 180 / M_PI : 0;
    w.outcome.heading_deg = std::abs(heading) * 180 / M_PI;
    log_.skill_successes += w.outcome.outcome == "success";
  }

  // A fall is lying on the ground (FallRule, as in the fall-recovery trials): a flip or a
  // roll that lands on the feet is not one.
  void note_fall(double t, bool in_skill) {
    if (lying_.update(!in_skill && is_lying(sim_, rules_.fall), t) && !log_.fell) {
      log_.fell = true;
      log_.fell_at = lying_.since;
      // The trigger (tilt held 0.1 s) may come before the robot has lain still long enough.
      if (last_trigger_ >= 0 && log_.fell_at - last_trigger_ <= windows_.trigger_before_fall)
        triggered_after_fall_ = true;
    }
  }

  // The estimator tick's telemetry row: reset triggers, estimates, contacts, tracking, trace.
  void score_row(double t, StateId state, bool in_window) {
    const TelemetryRow& r = episode_.last_row();
    if (r.reset_triggered) {
      last_trigger_ = t;
      ++log_.reset_triggers;
      if (r.truth.h > h_walk_) ++log_.false_resets;
      if (log_.fell && t - log_.fell_at <= windows_.reset_within) triggered_after_fall_ = true;
    }
    const auto truth = r.truth.as_array();
    if (!log_.fell) hold_row({t, r.estimates, truth, in_window});
    for (bool contact : r.contacts) last_contact_ = contact ? t : last_contact_;
    meter_.add(sim_, episode_.command(),
               !log_.fell && state == StateId::Locomotion && !in_window && t - changed_at_ >= 1.0);
    if (trace_) {
      trace_->time.push_back(t);
      trace_->truth.push_back(truth);
      std::vector<std::array<double, 4>> estimates;
      for (const auto& e : r.estimates) estimates.push_back(e.as_array());
      trace_->estimates.push_back(estimates);
      trace_->in_window.push_back(in_window);
      trace_->fallen.push_back(log_.fell);
    }
  }

  // Ticks while lying are held back: scored if the robot gets up in time, dropped if that
  // turns out to be the fall (the fall began when it started lying).
  void hold_row(HeldRow row) {
    held_.push_back(std::move(row));
    if (lying_.since >= 0) return;
    for (const auto& h : held_)
      for (size_t i = 0; i < names_.size(); ++i) {
        auto& e = log_.estimators[i];
        if (e.faulted_at >= 0 && h.time >= e.faulted_at) continue;  // a held output is no estimate
        const auto estimate = h.estimates[i].as_array();
        e.whole.add(estimate, h.truth);
        if (h.in_window) e.window.add(estimate, h.truth);
        for (int k = 0; k < 4; ++k) e.histogram[k].add(estimate[k] - h.truth[k]);
      }
    held_.clear();
  }

  // Outcomes of the skill requests, an airborne end, a missed reset and the tracking sums.
  void finish() {
    for (auto& w : watches_) {
      log_.skill_started += w.started;
      if (!w.decided)
        w.outcome.outcome = !w.started        ? "not started"
                            : w.landed_at < 0 ? "no landing"
                            : log_.fell       ? "fell"
                                              : "no verdict";
      w.outcome.requested_at = w.requested_at;
      w.outcome.skill = skill_name(w.skill);
      log_.skill_outcomes.push_back(w.outcome);
    }
    for (size_t i = watches_.size(); i < requests_.size(); ++i)  // the trial ended before the request
      log_.skill_outcomes.push_back({requests_[i].first, "not started", skill_name(requests_[i].second)});
    const double end = player_.scenario_time();
    if (!log_.fell && log_.failure.empty() && end - last_contact_ > windows_.airborne_at_end)
      log_.failure = "off the ground for the last " + seconds_text(end - last_contact_) + " of the scenario";
    log_.missed_reset = log_.fell && !triggered_after_fall_ && end - log_.fell_at >= windows_.reset_within;
    log_.tracking_sum = meter_.squared_sums();
    log_.tracking_ticks = meter_.count();
  }

  // In setup order: the constructor's initializers run in the order declared here.
  const ScenarioRunSpec& spec_;
  const Scenario& script_;
  Trace* trace_;
  EngineConfig engine_;
  Episode episode_;
  std::vector<std::string> names_;  // the episode's estimators, teacher-forced twins last
  int driver_;
  ScenarioPlayer player_;
  const Sim& sim_;
  const TrialRules& rules_;
  const ScenarioTrialWindows& windows_;
  double h_walk_, dt_;
  TrackingMeter meter_;
  std::vector<std::pair<double, Skill>> requests_;
  LyingClock lying_;
  TrialLog log_;
  std::vector<SkillWatch> watches_;
  Command last_command_;
  double changed_at_ = 0;
  bool triggered_after_fall_ = false;
  double last_trigger_ = -1;
  double last_contact_ = 0;  // scenario time a foot last touched the ground
  std::vector<HeldRow> held_;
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

std::string scenario_task_name(const nlohmann::json& scenario, const std::filesystem::path& file) {
  const std::string name = scenario.is_object() ? scenario.value("name", "") : "";
  return name.empty() ? file.stem().string() : name;
}

TrialLog run_scenario_trial(const ScenarioRunSpec& spec, const Scenario& script, int index, Trace* trace) {
  return ScenarioTrial(spec, script, index, trace).run();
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
