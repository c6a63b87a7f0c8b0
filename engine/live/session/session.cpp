#include "engine/live/session/session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/text.h"
#include "engine/policy/skill_table.h"
#include "engine/robot/estimator_factory.h"
#include "engine/scenario/apply.h"

namespace set::session {

std::string pose_overlay(const PoseSnapshot& pose) {
  char text[96];
  std::snprintf(text, sizeof text, "t %.2f s  %s", pose.scenario_time, state_name(pose.state));
  return text;
}

namespace {
// The skills a policy has, in the order the dashboard lists them.
std::vector<Skill> skills_of(const Policy& policy) {
  std::vector<Skill> skills;
  for (Skill s : all_skills())
    if (policy.skill_available(s)) skills.push_back(s);
  return skills;
}
}  // namespace

void Session::CurrentEpisode::begin(uint64_t seed, InitialPose pose, StateId start, double time, bool counted) {
  seed_ = seed;
  pose_ = pose;
  start_ = start;
  start_time_ = time;
  if (counted) ++number_;
}

Session::Session(const EngineConfig& engine, const PolicyConfig& policy, const std::vector<std::string>& estimators,
                 SessionOptions options, EstimatorFactory factory)
    : episode_(std::make_unique<Episode>(engine, policy)),
      estimators_(*episode_, estimators, factory),
      policies_(options.policy, policy),
      pacing_(options.clock, options.speed),
      recorder_(static_cast<size_t>(episode_->sim().model()->nq), estimators_.names().size(),
                estimators_.widest_attention(), engine.sim.estimator_hz, options.history_seconds),
      telemetry_(options.telemetry_capacity) {
  int driver = estimators_.index(options.driver);
  if (driver < 0) throw std::invalid_argument("driver estimator '" + options.driver + "' is not loaded");
  episode_->set_driver(driver);
  if (options.speed < Limits::kSpeedMin || options.speed > Limits::kSpeedMax)
    throw std::invalid_argument("speed must be in [0.1, 2]");
  model_.reset(mj_copyModel(nullptr, episode_->sim().model()));
  trunk_body_ = episode_->sim().index().trunk_body;
  policy_dt_ = 1.0 / engine.sim.policy_hz;
  randomization_ = engine.randomization.enabled;
  policies_.drive(options.policy, skills_of(episode_->policy()));
  reset_episode(options.seed, options.pose, options.start_state);
}

Session::~Session() { stop(); }

void Session::start() {
  if (running_) return;
  queue_.restart();
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void Session::stop() {
  queue_.stop();
  if (thread_.joinable()) thread_.join();
  running_ = false;
  telemetry_.stop();
  published_.notify_pose();
  queue_.notify_applied();
}

bool Session::skill_available(Skill skill) const { return policies_.skill_available(skill); }

void Session::add_policy(const std::string& name, const PolicyConfig& policy) {
  if (running_) throw std::logic_error("add_policy after start()");
  policies_.add(name, policy);
}

std::vector<std::string> Session::policy_names() const { return policies_.names(); }

uint64_t Session::set_policy(const std::string& name) {
  const auto names = policy_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw std::invalid_argument("name: unknown policy '" + name + "' (this server has " + join(names) + ")");
  return submit(PolicyRequest{name});
}

// ---- requests -----------------------------------------------------------------------------------

uint64_t Session::set_command(double vx, double vy, double yaw_rate) {
  return submit(Request(make_command_request(vx, vy, yaw_rate, policies_.command_range())));
}

uint64_t Session::request_skill(Skill skill, std::optional<double> height) {
  if (skill == Skill::None) throw std::invalid_argument("type: must be " + skill_choices());
  SkillRequest request = make_skill_request(skill, height);
  if (!skill_available(skill))
    throw Unavailable(std::string("skill not available yet: the policy has no ") + skill_name(skill) + " skill");
  return submit(Request(request));
}

uint64_t Session::push(const PushRequest& push) { return submit(Request(validated_push(push))); }

uint64_t Session::set_estimator(const std::string& name) {
  return submit(Request(EstimatorRequest{estimators_.check(name)}));
}

uint64_t Session::pause() { return submit(PauseRequest{true}); }
uint64_t Session::resume() { return submit(PauseRequest{false}); }

uint64_t Session::step(int ticks) {
  if (ticks < 1 || ticks > Limits::kStepTicksMax)
    throw std::invalid_argument("value: step ticks must be in [1, " + std::to_string(Limits::kStepTicksMax) + "]");
  return submit(StepRequest{ticks});
}

uint64_t Session::set_speed(double speed) {
  if (!(speed >= Limits::kSpeedMin && speed <= Limits::kSpeedMax))
    throw std::invalid_argument("value: speed must be in [0.1, 2]");
  return submit(SpeedRequest{speed});
}

uint64_t Session::reset(std::optional<uint64_t> seed) { return submit(ResetRequest{seed ? *seed : status().seed}); }

uint64_t Session::load_scenario(const nlohmann::json& json) {
  Scenario scenario = parse_scenario(json, policies_.command_range(), "");
  for (const auto& event : scenario.events)
    if (auto* r = std::get_if<SkillRequest>(&event.request); r && !skill_available(r->skill))
      throw Unavailable(std::string("skill not available yet: the policy has no ") + skill_name(r->skill) + " skill");
  for (const auto& name : scenario.event_estimators()) estimators_.check(name);
  if (!scenario.estimator.empty()) estimators_.check(scenario.estimator);
  return submit(std::move(scenario));
}

bool Session::wait_applied(uint64_t id, std::chrono::milliseconds timeout) const {
  return queue_.wait_applied(id, timeout);
}

// ---- sim thread ---------------------------------------------------------------------------------

void Session::run() {
  pacing_.restart(episode_->sim().time());
  while (!queue_.stopping()) {
    try {
      run_until_stopped();
    } catch (const std::exception& e) {
      // Nothing a client sends should get here; if something does, the server runs on.
      const std::string text =
          std::string("the simulation stopped on an error (") + e.what() + "); a new episode began";
      reset_episode(current_.seed(), current_.pose(), current_.start());
      post_notice(0, text);
    }
  }
}

void Session::run_until_stopped() {
  while (!queue_.stopping()) {
    if (fork_.replaying()) {
      replay_fork_tick();
      continue;
    }
    drain_requests();
    apply_due_scenario_events();
    if (pacing_.paused()) {
      if (steps_.ticks > 0) {
        tick_once();
        if (--steps_.ticks == 0) {
          queue_.mark_applied(steps_.request);
          publish_status();
          queue_.notify_applied();
        }
        continue;
      }
      queue_.wait_for(std::chrono::milliseconds(20));
      continue;
    }
    // Real-time pacing: sim time advances speed seconds per wall second from the anchor.
    if (auto wake = pacing_.wait_for_tick(episode_->sim().time())) {
      queue_.wait_until(pacing_.clock(), *wake);
      continue;
    }
    tick_once();
  }
}

void Session::drain_requests() {
  while (steps_.ticks == 0 && !fork_.replaying()) {  // a fork's replay runs before anything queued after it
    auto q = queue_.pop();
    if (!q) return;
    bool is_step = std::holds_alternative<StepRequest>(q->request);
    try {
      apply(q->request);
    } catch (const std::exception&) {
      // Requests were checked when queued; one that still fails here changes nothing.
    }
    if (is_step && steps_.ticks > 0) {
      steps_.request = q->id;  // marked applied once its ticks ran
      publish_status();
      return;
    }
    queue_.mark_applied(q->id);
    publish_status();  // after marking it: the status a woken waiter reads names this request
    queue_.notify_applied();
  }
}

void Session::apply_request(const Request& request) {
  on_applied(request, set::apply(*episode_, request, estimators_.names()));
}

void Session::on_applied(const Request& request, const Applied& a) {
  const double t = scenario_time();
  events_.record(t, a.effective);
  recorder_.event(t, a.text);
  if (a.outcome != Outcome::Applied) post_notice(t, a.outcome == Outcome::Clamped ? "command: " + a.reason : a.text);
  if (std::holds_alternative<SkillRequest>(request)) recorder_.mark(kMarkSkill, a.text);
  if (std::holds_alternative<PushRequest>(request)) recorder_.mark(kMarkPush, a.text);
  if (std::holds_alternative<EstimatorRequest>(request)) recorder_.mark(kMarkEstimator, a.text);
}

void Session::apply(const Control& control) {
  if (auto* r = std::get_if<Request>(&control)) {
    apply_request(*r);
  } else if (auto* r = std::get_if<PauseRequest>(&control)) {
    if (r->paused) {
      pacing_.pause();
    } else {
      leave_review();
      pacing_.resume(episode_->sim().time());
    }
  } else if (auto* r = std::get_if<StepRequest>(&control)) {
    leave_review();
    pacing_.pause();
    steps_.ticks = r->ticks;
  } else if (auto* r = std::get_if<SpeedRequest>(&control)) {
    pacing_.set_speed(r->speed, episode_->sim().time());
  } else if (auto* r = std::get_if<ResetRequest>(&control)) {
    leave_review();
    reset_episode(r->seed, current_.pose(), current_.start());
  } else if (auto* r = std::get_if<PolicyRequest>(&control)) {
    leave_review();
    if (const PolicyConfig* config = policies_.find(r->name)) episode_->set_policy(*config);
    policies_.drive(r->name, skills_of(episode_->policy()));
    reset_episode(current_.seed(), current_.pose(), current_.start());
    post_notice(0, "policy " + r->name + " drives from a new episode (seed " + std::to_string(current_.seed()) + ")");
  } else if (auto* scenario = std::get_if<Scenario>(&control)) {
    leave_review();
    start_scenario(*scenario);
  } else if (auto* fork = std::get_if<ForkRequest>(&control)) {
    leave_review();
    if (fork->episode != current_.number()) {
      post_notice(scenario_time(), "fork dropped: a new episode began before it");
      return;
    }
    start_scenario(fork->replay);
    steps_.ticks = 0;
    fork_.begin(*fork);
  }
}

void Session::start_scenario(const Scenario& scenario) {
  PlayOptions play;
  play.check = false;  // each request was checked when it was queued
  play.on_applied = [this](const Request& request, const Applied& a) { on_applied(request, a); };
  player_.emplace(*episode_, scenario, estimators_.names(), std::move(play));
  player_->reset();  // the episode from the scenario's seed, pose and start state
  begin_episode(scenario.seed, scenario.pose, scenario.start);
  if (!scenario.estimator.empty()) {
    episode_->set_driver(estimators_.index(scenario.estimator));
    events_.set_driver(driver_name());
  }
}

void Session::apply_due_scenario_events() {
  if (player_) player_->apply_due();
}

void Session::reset_episode(uint64_t seed, InitialPose pose, StateId start) {
  player_.reset();
  episode_->reset(seed, pose, start);
  begin_episode(seed, pose, start);
}

void Session::begin_episode(uint64_t seed, InitialPose pose, StateId start) {
  current_.begin(seed, pose, start, episode_->sim().time(), published_.has_published());
  recorder_.new_episode();
  telemetry_.clear();
  events_.start(seed, pose, start, randomization_, driver_name());
  notices_.clear();
  pacing_.restart(episode_->sim().time());
  tick_pose_only();
  publish_status();
}

void Session::tick_pose_only() {
  const Sim& sim = episode_->sim();
  const double start_time = current_.start_time();
  const StateId state = episode_->policy().state();
  published_.publish_pose([&](PoseSnapshot& pose) {
    pose.time = sim.time();
    pose.scenario_time = sim.time() - start_time;
    pose.state = state;
    pose.qpos.assign(sim.data()->qpos, sim.data()->qpos + sim.model()->nq);
  });
}

bool Session::report_after_tick() {
  if (episode_->diverged()) {
    const std::string text = "the simulation diverged at " +
                             seconds_text(episode_->diverged_at() - current_.start_time()) + "; a new episode began";
    reset_episode(current_.seed(), current_.pose(), current_.start());
    post_notice(0, text);
    return true;
  }
  notices_.post_new_faults(episode_->estimator_faults(), episode_->driver(), current_.start_time());
  const Policy::SkillReport& skill = episode_->policy().skill_report();
  if (notices_.post_if_new(skill, scenario_time())) recorder_.mark(kMarkReport, skill.text);
  if (episode_->policy().reset_triggered_this_tick()) recorder_.mark(kMarkFall, "fell: the reset policy took over");
  return false;
}

void Session::tick_once() {
  bool new_row = episode_->tick();
  if (report_after_tick()) return;
  pacing_.ticked(episode_->sim().time());
  tick_pose_only();
  if (new_row) {
    const TelemetryRow& row = episode_->last_row();
    TelemetrySample s;
    s.episode = current_.number();
    s.time = row.time - current_.start_time();
    s.truth = row.truth;
    s.estimates = row.estimates;
    s.latency_us = estimators_.latency_us();
    s.driver = episode_->driver();
    s.command = row.command;
    s.state = row.state;
    s.contacts = row.contacts;
    s.reset_triggered = row.reset_triggered;
    s.reset_triggers = episode_->policy().reset_triggers();
    s.real_time_factor = pacing_.real_time_factor();
    s.applied_request = queue_.applied();
    const LoadedEstimators::Attending* watched = estimators_.watched(s.driver);
    recorder_.record(*episode_, current_.start_time(), current_.number(), watched ? watched->first : -1,
                     watched ? watched->second->attention() : nullptr);
    telemetry_.push(std::move(s));
  }
  publish_status();
  published_.notify_pose();
}

void Session::publish_status() {
  const Sim& sim = episode_->sim();
  SessionStatus s;
  s.time = sim.time();
  s.scenario_time = sim.time() - current_.start_time();
  s.paused = pacing_.paused();
  s.speed = pacing_.speed();
  s.real_time_factor = pacing_.shown_real_time_factor();
  s.state = state_name(episode_->policy().state());
  s.driver = driver_name();
  s.policy = policies_.driving();
  s.seed = current_.seed();
  s.command = episode_->command();
  s.reset_triggers = episode_->policy().reset_triggers();
  s.divergences = sim.divergences();
  for (const auto& f : episode_->estimator_faults()) s.faulted_estimators.push_back(f.name);
  s.applied_request = queue_.applied();
  s.episode = current_.number();
  s.last_sample = telemetry_.last_seq();
  published_.publish_status(std::move(s));
}

// ---- reads --------------------------------------------------------------------------------------

SessionStatus Session::status() const {
  SessionStatus s = published_.status();
  notices_.read(s.last_notice, s.notices);  // here, not at each tick's publish: the text is copied only when read
  return s;
}

std::vector<TelemetrySample> Session::samples_after(uint64_t after_seq, size_t max) const {
  return telemetry_.after(after_seq, max);
}

uint64_t Session::wait_samples(uint64_t after_seq, std::chrono::milliseconds timeout) const {
  return telemetry_.wait(after_seq, timeout);
}

PoseSnapshot Session::pose() const { return published_.pose(); }

// The attention stored with the reviewed tick, else with this episode's newest tick (none yet:
// the first attending estimator's, with no tokens).
std::optional<AttentionReading> Session::attention() const {
  if (estimators_.attending().empty()) return std::nullopt;
  HistoryFrame f;
  bool found = false;
  if (auto reviewed = published_.reviewed()) f = std::move(*reviewed), found = true;
  found = found || history().nearest(status().episode, INFINITY, 0, f);
  if (!found || f.attention_estimator < 0)
    return AttentionReading{estimators_.name(estimators_.attending().front().first), 0, {}};
  return AttentionReading{estimators_.name(f.attention_estimator), f.time, std::move(f.attention)};
}

uint64_t Session::wait_pose(uint64_t after_seq, std::chrono::milliseconds timeout) const {
  return published_.wait_pose(after_seq, timeout, [this] { return queue_.stopping(); });
}

nlohmann::json Session::scenario() const { return events_.to_json(status().scenario_time); }

}  // namespace set::session
