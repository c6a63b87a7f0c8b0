#include "engine/live/session/session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "common/text.h"
#include "engine/robot/estimator_factory.h"
#include "engine/scenario/apply.h"

namespace set::session {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Wraps an estimator to time its update() (the "estimator latency" of the telemetry).
class TimedEstimator : public Estimator {
 public:
  explicit TimedEstimator(std::unique_ptr<Estimator> inner) : inner_(std::move(inner)) {}
  void reset() override { inner_->reset(); }
  Privileged update(const Observation& o, const ImuExtension& imu) override {
    auto t0 = Clock::now();
    Privileged p = inner_->update(o, imu);
    last_us_ = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    return p;
  }
  std::string_view name() const override { return inner_->name(); }
  const AttentionSnapshot* attention() const override { return inner_->attention(); }
  double* latency_slot() { return &last_us_; }

 private:
  std::unique_ptr<Estimator> inner_;
  double last_us_ = 0;
};

}  // namespace

std::string pose_overlay(const PoseSnapshot& pose) {
  char text[96];
  std::snprintf(text, sizeof text, "t %.2f s  %s", pose.scenario_time, state_name(pose.state));
  return text;
}

namespace {
// The skills a policy has, in the order the dashboard lists them.
std::vector<Skill> skills_of(const Policy& policy) {
  std::vector<Skill> skills;
  for (Skill s : {Skill::Jump, Skill::Backflip, Skill::Sideflip})
    if (policy.skill_available(s)) skills.push_back(s);
  return skills;
}
}  // namespace

Session::Session(const EngineConfig& engine, const PolicyConfig& policy, const std::vector<std::string>& estimators,
                 SessionOptions options, EstimatorFactory factory)
    : options_(std::move(options)),
      clock_(options_.clock ? options_.clock : std::make_shared<SteadyWallClock>()),
      episode_(std::make_unique<Episode>(engine, policy)),
      telemetry_(options_.telemetry_capacity) {
  for (const auto& name : estimators) {
    std::unique_ptr<Estimator> e;
    if (is_builtin_estimator(name)) {
      e = episode_->make_builtin_estimator(name);
    } else if (factory) {
      e = factory(name, *episode_);
    }
    if (!e) {
      missing_estimators_.push_back(name);
      continue;
    }
    if (e->attention()) attending_.emplace_back(static_cast<int>(estimator_names_.size()), e.get());
    auto timed = std::make_unique<TimedEstimator>(std::move(e));
    latency_slots_.push_back(timed->latency_slot());
    estimator_names_.push_back(name);
    episode_->add_estimator(std::move(timed));
  }
  if (estimator_names_.empty()) throw std::invalid_argument("a session needs at least one estimator");
  latency_us_.assign(estimator_names_.size(), 0.0);
  int driver = estimator_index(options_.driver);
  if (driver < 0) throw std::invalid_argument("driver estimator '" + options_.driver + "' is not loaded");
  episode_->set_driver(driver);
  if (options_.speed < Limits::kSpeedMin || options_.speed > Limits::kSpeedMax)
    throw std::invalid_argument("speed must be in [0.1, 2]");
  speed_ = options_.speed;
  model_.reset(mj_copyModel(nullptr, episode_->sim().model()));
  trunk_body_ = episode_->sim().index().trunk_body;
  policy_dt_ = 1.0 / engine.sim.policy_hz;
  command_range_ = policy.command_range;
  randomization_ = engine.randomization.enabled;
  policies_.emplace_back(options_.policy, policy);
  policy_name_ = options_.policy;
  skills_ = skills_of(episode_->policy());
  size_t attention_floats = 0;
  for (const auto& entry : attending_)
    attention_floats = std::max(attention_floats, entry.second->attention()->weights.size());
  history_frame_.qpos.assign(static_cast<size_t>(model_->nq), 0.0);
  history_frame_.estimates.assign(estimator_names_.size(), Privileged{});
  history_frame_.attention.weights.reserve(attention_floats);
  HistoryFrame shape = history_frame_;
  shape.attention.weights.assign(attention_floats, 0.0f);  // each slot's room for the widest attention
  history_ = std::make_unique<StateHistory>(shape, engine.sim.estimator_hz, options_.history_seconds);
  reset_episode(options_.seed, options_.pose, options_.start_state);
}

Session::~Session() { stop(); }

void Session::start() {
  if (running_) return;
  stopping_ = false;
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void Session::stop() {
  {
    std::lock_guard lock(queue_mutex_);  // a waiter checks stopping_ under this lock: no lost wake-up
    stopping_ = true;
  }
  queue_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  running_ = false;
  telemetry_.stop();
  pose_cv_.notify_all();
  applied_cv_.notify_all();
}

int Session::estimator_index(const std::string& name) const { return index_of_estimator(estimator_names_, name); }

bool Session::skill_available(Skill skill) const {
  std::lock_guard lock(out_mutex_);
  return std::find(skills_.begin(), skills_.end(), skill) != skills_.end();
}

void Session::add_policy(const std::string& name, const PolicyConfig& policy) {
  if (running_) throw std::logic_error("add_policy after start()");
  for (const auto& p : policies_)
    if (p.first == name) throw std::invalid_argument("policy '" + name + "' added twice");
  policies_.emplace_back(name, policy);
}

std::vector<std::string> Session::policy_names() const {
  std::vector<std::string> names;
  for (const auto& p : policies_) names.push_back(p.first);
  return names;
}

uint64_t Session::set_policy(const std::string& name) {
  const auto names = policy_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw std::invalid_argument("name: unknown policy '" + name + "' (this server has " + join(names) + ")");
  return submit(PolicyRequest{name});
}

// ---- requests -----------------------------------------------------------------------------------

uint64_t Session::submit(Control request) {
  uint64_t id;
  {
    std::lock_guard lock(queue_mutex_);
    id = ++next_id_;
    queue_.push_back({id, std::move(request)});
  }
  queue_cv_.notify_all();
  return id;
}

uint64_t Session::set_command(double vx, double vy, double yaw_rate) {
  return submit(Request(make_command_request(vx, vy, yaw_rate, command_range_)));
}

uint64_t Session::request_skill(Skill skill, std::optional<double> height) {
  if (skill == Skill::None) throw std::invalid_argument("type: must be jump, backflip or sideflip");
  SkillRequest request = make_skill_request(skill, height);
  if (!skill_available(skill))
    throw Unavailable(std::string("skill not available yet: the policy has no ") + skill_name(skill) + " skill");
  return submit(Request(request));
}

uint64_t Session::push(const PushRequest& push) { return submit(Request(validated_push(push))); }

void Session::check_estimator(const std::string& name) const {
  if (estimator_index(name) >= 0) return;
  const std::string loaded = join(estimator_names_);
  if (std::find(estimator_kinds().begin(), estimator_kinds().end(), name.substr(0, name.find(':'))) !=
      estimator_kinds().end())
    throw Unavailable("estimator '" + name + "' is not loaded in this session (loaded: " + loaded + ")");
  throw std::invalid_argument("name: unknown estimator '" + name + "' (loaded: " + loaded + ")");
}

uint64_t Session::set_estimator(const std::string& name) {
  check_estimator(name);
  return submit(Request(EstimatorRequest{estimator_names_[estimator_index(name)]}));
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
  Scenario scenario = parse_scenario(json, command_range_, "");
  for (const auto& [t, request] : scenario.events)
    if (auto* r = std::get_if<SkillRequest>(&request); r && !skill_available(r->skill))
      throw Unavailable(std::string("skill not available yet: the policy has no ") + skill_name(r->skill) + " skill");
  for (const auto& name : scenario.event_estimators()) check_estimator(name);
  if (!scenario.estimator.empty()) check_estimator(scenario.estimator);
  return submit(std::move(scenario));
}

bool Session::wait_applied(uint64_t id, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(queue_mutex_);
  return applied_cv_.wait_for(lock, timeout, [&] { return applied_id_ >= id || stopping_; }) && applied_id_ >= id;
}

// ---- sim thread ---------------------------------------------------------------------------------

void Session::anchor_pacing() {
  anchor_wall_ = clock_->now();
  anchor_sim_ = episode_->sim().time();
}

void Session::run() {
  anchor_pacing();
  rtf_wall_ = anchor_wall_;
  rtf_sim_ = anchor_sim_;
  while (!stopping_) {
    try {
      run_until_stopped();
    } catch (const std::exception& e) {
      // Nothing a client sends should get here; if something does, the server runs on.
      const std::string text = std::string("the simulation stopped on an error (") + e.what() + "); a new episode began";
      reset_episode(seed_, initial_pose_, start_state_);
      post_notice(0, text);
    }
  }
}

void Session::run_until_stopped() {
  while (!stopping_) {
    if (fork_) {
      replay_fork_tick();
      continue;
    }
    drain_requests();
    apply_due_scenario_events();
    if (paused_) {
      if (steps_pending_ > 0) {
        tick_once();
        if (--steps_pending_ == 0) {
          {
            std::lock_guard lock(queue_mutex_);
            applied_id_ = std::max(applied_id_, step_request_id_);
          }
          publish_status();
          applied_cv_.notify_all();
        }
        continue;
      }
      std::unique_lock lock(queue_mutex_);
      queue_cv_.wait_for(lock, std::chrono::milliseconds(20), [&] { return !queue_.empty() || stopping_; });
      continue;
    }
    // Real-time pacing: sim time advances speed_ seconds per wall second from the anchor.
    auto now = clock_->now();
    double wall = seconds_between(anchor_wall_, now);
    double due = (episode_->sim().time() - anchor_sim_) / speed_;  // wall time the next tick is due
    if (due > wall) {
      auto wake = anchor_wall_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(due));
      std::unique_lock lock(queue_mutex_);
      clock_->wait_until(lock, queue_cv_, wake, [&] { return !queue_.empty() || stopping_.load(); });
      continue;
    }
    // More than 0.1 s behind (slow machine, debugger): run on from here rather than in a burst.
    if (wall - due > 0.1) anchor_pacing();
    tick_once();
  }
}

void Session::drain_requests() {
  while (steps_pending_ == 0 && !fork_) {  // a fork's replay runs before anything queued after it
    Queued q;
    {
      std::lock_guard lock(queue_mutex_);
      if (queue_.empty()) return;
      q = std::move(queue_.front());
      queue_.pop_front();
    }
    bool is_step = std::holds_alternative<StepRequest>(q.request);
    try {
      apply(q.request);
    } catch (const std::exception&) {
      // Requests were checked when queued; one that still fails here changes nothing.
    }
    if (is_step && steps_pending_ > 0) {
      step_request_id_ = q.id;  // marked applied once its ticks ran
      publish_status();
      return;
    }
    {
      std::lock_guard lock(queue_mutex_);
      applied_id_ = std::max(applied_id_, q.id);
    }
    publish_status();  // after marking it: the status a woken waiter reads names this request
    applied_cv_.notify_all();
  }
}

void Session::apply_request(const Request& request) {
  Applied a = set::apply(*episode_, request, estimator_names_);
  record_event(a.effective);
  last_event_time_ = episode_->sim().time() - episode_start_time_;
  std::snprintf(last_event_.data(), last_event_.size(), "%s", a.text.c_str());
  if (a.outcome != Outcome::Applied)
    post_notice(last_event_time_, a.outcome == Outcome::Clamped ? "command: " + a.reason : a.text);
  if (std::holds_alternative<SkillRequest>(request)) mark(kMarkSkill, a.text);
  if (std::holds_alternative<PushRequest>(request)) mark(kMarkPush, a.text);
  if (std::holds_alternative<EstimatorRequest>(request)) mark(kMarkEstimator, a.text);
}

void Session::mark(HistoryMark kind, const std::string& text) {
  pending_marks_ |= kind;
  const size_t used = std::strlen(pending_mark_text_.data());
  std::snprintf(pending_mark_text_.data() + used, pending_mark_text_.size() - used, "%s%s", used ? "; " : "",
                text.c_str());
}

void Session::post_notice(double time, std::string text) {
  std::lock_guard lock(out_mutex_);
  last_notice_ = {time, std::move(text)};
  ++notices_;
}

void Session::apply(const Control& control) {
  if (auto* r = std::get_if<Request>(&control)) {
    apply_request(*r);
  } else if (auto* r = std::get_if<PauseRequest>(&control)) {
    if (!r->paused) leave_review();
    if (paused_ && !r->paused) {
      anchor_pacing();
      rtf_wall_ = anchor_wall_, rtf_sim_ = anchor_sim_;
    }
    paused_ = r->paused;
    if (paused_) rtf_ = 0;
  } else if (auto* r = std::get_if<StepRequest>(&control)) {
    leave_review();
    paused_ = true;
    rtf_ = 0;
    steps_pending_ = r->ticks;
  } else if (auto* r = std::get_if<SpeedRequest>(&control)) {
    speed_ = r->speed;
    anchor_pacing();
  } else if (auto* r = std::get_if<ResetRequest>(&control)) {
    leave_review();
    reset_episode(r->seed, initial_pose_, start_state_);
  } else if (auto* r = std::get_if<PolicyRequest>(&control)) {
    leave_review();
    for (const auto& [name, config] : policies_)
      if (name == r->name) episode_->set_policy(config);
    std::vector<Skill> skills = skills_of(episode_->policy());
    {
      std::lock_guard lock(out_mutex_);
      skills_ = std::move(skills);
    }
    policy_name_ = r->name;
    reset_episode(seed_, initial_pose_, start_state_);
    post_notice(0, "policy " + r->name + " drives from a new episode (seed " + std::to_string(seed_) + ")");
  } else if (auto* scenario = std::get_if<Scenario>(&control)) {
    leave_review();
    start_scenario(*scenario);
  } else if (auto* fork = std::get_if<ForkRequest>(&control)) {
    leave_review();
    if (fork->episode != episode_count_) {
      post_notice(episode_->sim().time() - episode_start_time_, "fork dropped: a new episode began before it");
      return;
    }
    start_scenario(fork->replay);
    steps_pending_ = 0;
    fork_ = *fork;
    fork_started_ = Clock::now();
    std::lock_guard lock(out_mutex_);
    fork_progress_ = ForkProgress{.active = true, .until = fork->until, .driver = fork->estimator};
  }
}

void Session::start_scenario(const Scenario& scenario) {
  reset_episode(scenario.seed, scenario.pose, scenario.start);
  if (!scenario.estimator.empty()) {
    episode_->set_driver(estimator_index(scenario.estimator));
    events_.set_driver(estimator_names_[episode_->driver()]);
  }
  scheduled_ = scenario.events;
  next_scheduled_ = 0;
}

void Session::apply_due_scenario_events() {
  double t = episode_->sim().time() - episode_start_time_;
  while (next_scheduled_ < scheduled_.size() && scheduled_[next_scheduled_].t <= t + 1e-9)
    apply_request(scheduled_[next_scheduled_++].request);
}

void Session::reset_episode(uint64_t seed, InitialPose pose, StateId start) {
  episode_->reset(seed, pose, start);
  seed_ = seed;
  initial_pose_ = pose;
  start_state_ = start;
  episode_start_time_ = episode_->sim().time();
  scheduled_.clear();
  next_scheduled_ = 0;
  pending_marks_ = 0;
  pending_mark_text_[0] = '\0';
  last_event_[0] = '\0';
  last_event_time_ = -1;
  faults_noticed_ = 0;
  skill_reports_noticed_ = 0;
  {
    std::lock_guard lock(out_mutex_);
    if (status_.last_sample > 0 || pose_seq_ > 0) ++episode_count_;
    telemetry_.clear();
    events_.start(seed, pose, start, randomization_, estimator_names_[episode_->driver()]);
    last_notice_ = RequestNotice{};
    notices_ = 0;
  }
  anchor_pacing();
  rtf_wall_ = anchor_wall_, rtf_sim_ = anchor_sim_;
  tick_pose_only();
  publish_status();
}

void Session::record_event(const Request& request) {
  events_.record(episode_->sim().time() - episode_start_time_, request);
}

void Session::tick_pose_only() {
  const Sim& sim = episode_->sim();
  std::lock_guard lock(out_mutex_);
  pose_.seq = ++pose_seq_;
  pose_.time = sim.time();
  pose_.scenario_time = sim.time() - episode_start_time_;
  pose_.state = episode_->policy().state();
  pose_.qpos.assign(sim.data()->qpos, sim.data()->qpos + sim.model()->nq);
}

bool Session::report_after_tick() {
  if (episode_->diverged()) {
    const std::string text = "the simulation diverged at " +
                             seconds_text(episode_->diverged_at() - episode_start_time_) + "; a new episode began";
    reset_episode(seed_, initial_pose_, start_state_);
    post_notice(0, text);
    return true;
  }
  const auto& faults = episode_->estimator_faults();
  for (; faults_noticed_ < faults.size(); ++faults_noticed_) {
    const EstimatorFault& f = faults[faults_noticed_];
    post_notice(f.time - episode_start_time_,
                "estimator " + f.name + " failed: its estimate is not finite (held at its last finite value)" +
                    (f.estimator == episode_->driver() ? "; choose another driver" : ""));
  }
  const Policy::SkillReport& skill = episode_->policy().skill_report();
  if (skill.seq != skill_reports_noticed_) {
    skill_reports_noticed_ = skill.seq;
    post_notice(episode_->sim().time() - episode_start_time_, skill.text);
    mark(kMarkReport, skill.text);
  }
  if (episode_->policy().reset_triggered_this_tick()) mark(kMarkFall, "fell: the reset policy took over");
  return false;
}

void Session::tick_once() {
  bool new_row = episode_->tick();
  if (report_after_tick()) return;
  const Sim& sim = episode_->sim();
  auto now = clock_->now();
  double window = seconds_between(rtf_wall_, now);
  if (window >= 0.5) {
    rtf_ = std::max(0.0, sim.time() - rtf_sim_) / window;
    rtf_wall_ = now, rtf_sim_ = sim.time();
  }
  tick_pose_only();
  if (new_row) {
    const TelemetryRow& row = episode_->last_row();
    for (size_t i = 0; i < latency_us_.size(); ++i) latency_us_[i] = *latency_slots_[i];
    TelemetrySample s;
    s.episode = episode_count_;
    s.time = row.time - episode_start_time_;
    s.truth = row.truth;
    s.estimates = row.estimates;
    s.latency_us = latency_us_;
    s.driver = episode_->driver();
    s.command = row.command;
    s.state = row.state;
    s.contacts = row.contacts;
    s.reset_triggered = row.reset_triggered;
    s.reset_triggers = episode_->policy().reset_triggers();
    s.real_time_factor = rtf_;
    {
      std::lock_guard lock(queue_mutex_);
      s.applied_request = applied_id_;
    }
    const std::pair<int, const Estimator*>* watched = nullptr;  // the driver if it attends, else the first
    for (const auto& entry : attending_)
      if (!watched || entry.first == s.driver) watched = &entry;
    history_frame_.attention_estimator = watched ? watched->first : -1;
    if (watched) history_frame_.attention = *watched->second->attention();
    record_history();
    std::lock_guard lock(out_mutex_);
    telemetry_.push(std::move(s));
  }
  publish_status();
  pose_cv_.notify_all();
}

void Session::record_history() {
  const Sim& sim = episode_->sim();
  HistoryFrame& f = history_frame_;
  std::copy_n(sim.data()->qpos, f.qpos.size(), f.qpos.begin());
  f.time = sim.time() - episode_start_time_;
  f.episode = episode_count_;
  const TelemetryRow& row = episode_->last_row();
  f.driver = episode_->driver();
  f.truth = row.truth;
  std::copy(row.estimates.begin(), row.estimates.end(), f.estimates.begin());
  f.state = episode_->policy().state();
  std::snprintf(f.skill_phase.data(), f.skill_phase.size(), "%s", episode_->policy().skill_phase());
  f.command = episode_->command();
  f.reset_triggers = episode_->policy().reset_triggers();
  f.event = last_event_;
  f.event_time = last_event_time_;
  f.marks = pending_marks_;
  f.mark_text = pending_mark_text_;
  pending_marks_ = 0;
  pending_mark_text_[0] = '\0';
  history_->record(f);
}

void Session::publish_status() {
  const Sim& sim = episode_->sim();
  SessionStatus s;
  s.time = sim.time();
  s.scenario_time = sim.time() - episode_start_time_;
  s.paused = paused_;
  s.speed = speed_;
  s.real_time_factor = paused_ ? 0 : rtf_;
  s.state = state_name(episode_->policy().state());
  s.driver = estimator_names_[episode_->driver()];
  s.policy = policy_name_;
  s.seed = seed_;
  s.command = episode_->command();
  s.reset_triggers = episode_->policy().reset_triggers();
  s.divergences = sim.divergences();
  for (const auto& f : episode_->estimator_faults()) s.faulted_estimators.push_back(f.name);
  {
    std::lock_guard lock(queue_mutex_);
    s.applied_request = applied_id_;
  }
  std::lock_guard lock(out_mutex_);
  s.episode = episode_count_;
  s.last_sample = telemetry_.last_seq();
  s.pose_seq = pose_seq_;
  status_ = s;
}

// ---- reads --------------------------------------------------------------------------------------

SessionStatus Session::status() const {
  std::lock_guard lock(out_mutex_);
  SessionStatus s = status_;
  s.last_notice = last_notice_;  // here, not at each tick's publish: the text is copied only when read
  s.notices = notices_;
  s.reviewing = review_.has_value();
  s.review_time = review_ ? review_->time : -1;
  return s;
}

std::vector<TelemetrySample> Session::samples_after(uint64_t after_seq, size_t max) const {
  return telemetry_.after(after_seq, max);
}

uint64_t Session::wait_samples(uint64_t after_seq, std::chrono::milliseconds timeout) const {
  return telemetry_.wait(after_seq, timeout);
}

PoseSnapshot Session::pose() const {
  std::lock_guard lock(out_mutex_);
  if (!review_) return pose_;
  return {pose_seq_, review_->time, review_->time, true, review_->state, review_->qpos};
}

// The attention stored with the reviewed tick, else with this episode's newest tick (none yet:
// the first attending estimator's, with no tokens).
std::optional<AttentionReading> Session::attention() const {
  if (attending_.empty()) return std::nullopt;
  HistoryFrame f;
  bool found = false;
  {
    std::lock_guard lock(out_mutex_);
    if (review_) f = *review_, found = true;
  }
  found = found || history_->nearest(status().episode, INFINITY, 0, f);
  if (!found || f.attention_estimator < 0)
    return AttentionReading{estimator_names_[static_cast<size_t>(attending_.front().first)], 0, {}};
  return AttentionReading{estimator_names_[static_cast<size_t>(f.attention_estimator)], f.time, std::move(f.attention)};
}

uint64_t Session::wait_pose(uint64_t after_seq, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(out_mutex_);
  pose_cv_.wait_for(lock, timeout, [&] { return pose_seq_ > after_seq || stopping_; });
  return pose_seq_;
}

nlohmann::json Session::scenario() const { return events_.to_json(status().scenario_time); }

}  // namespace set::session
