#include "engine/session/session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/session/requests.h"
#include "engine/simple_estimators.h"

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
  double* latency_slot() { return &last_us_; }

 private:
  std::unique_ptr<Estimator> inner_;
  double last_us_ = 0;
};

}  // namespace

Session::Session(const EngineConfig& engine, const PolicyConfig& policy, const std::vector<std::string>& estimators,
                 SessionOptions options, EstimatorFactory factory)
    : options_(std::move(options)), episode_(std::make_unique<Episode>(engine, policy)) {
  for (const auto& name : estimators) {
    std::unique_ptr<Estimator> e;
    if (name == "truth") {
      e = std::make_unique<TruthEstimator>(episode_->sim());
    } else if (name == "none") {
      e = std::make_unique<NoEstimator>(policy.stand.h_walk);
    } else if (factory) {
      e = factory(name, *episode_);
    }
    if (!e) {
      missing_estimators_.push_back(name);
      continue;
    }
    if (const auto* set_estimator = dynamic_cast<const SetEstimator*>(e.get()))
      set_estimators_.emplace_back(static_cast<int>(estimator_names_.size()), set_estimator);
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
  if (options_.skills.from_policy) {
    options_.skills.available.clear();
    for (Skill s : {Skill::Jump, Skill::Backflip, Skill::Sideflip})
      if (episode_->policy().skill_available(s)) options_.skills.available.push_back(s);
  }
  size_t attention_floats = 0, longest_name = 0;
  for (const auto& [index, estimator] : set_estimators_) {
    attention_floats = std::max(attention_floats, estimator->last_attention().weights.size());
    longest_name = std::max(longest_name, estimator_names_[index].size());
  }
  attention_.snapshot.weights.reserve(attention_floats);  // the tick copies into these, never grows them
  attention_.estimator.reserve(longest_name);
  history_ = std::make_unique<StateHistory>(model_->nq, options_.history_fps, options_.history_seconds);
  history_frame_.qpos.assign(static_cast<size_t>(model_->nq), 0.0);
  reset_episode(options_.seed);
}

Session::~Session() { stop(); }

void Session::start() {
  if (running_) return;
  stopping_ = false;
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void Session::stop() {
  stopping_ = true;
  queue_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  running_ = false;
  samples_cv_.notify_all();
  pose_cv_.notify_all();
  applied_cv_.notify_all();
  frames_.wake_all();
}

int Session::estimator_index(const std::string& name) const {
  auto it = std::find(estimator_names_.begin(), estimator_names_.end(), name);
  if (it == estimator_names_.end() && name == "set")
    it = std::find(estimator_names_.begin(), estimator_names_.end(), "set:all");
  return it == estimator_names_.end() ? -1 : static_cast<int>(it - estimator_names_.begin());
}

bool Session::skill_available(Skill skill) const {
  const auto& a = options_.skills.available;
  return options_.skills.request && std::find(a.begin(), a.end(), skill) != a.end();
}

// ---- requests -----------------------------------------------------------------------------------

uint64_t Session::submit(Request request) {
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
  return submit(make_command_request(vx, vy, yaw_rate, command_range_, ""));
}

uint64_t Session::request_skill(Skill skill, std::optional<double> height) {
  if (skill == Skill::None) throw std::invalid_argument("type: must be jump, backflip or sideflip");
  double h = height.value_or(std::nan(""));
  if (height && !(h >= Limits::kJumpHeightMin && h <= Limits::kJumpHeightMax))
    throw std::invalid_argument("height: must be in [" + std::to_string(Limits::kJumpHeightMin) + ", " +
                                std::to_string(Limits::kJumpHeightMax) + "] m");
  if (!skill_available(skill))
    throw Unavailable(std::string("skill not available yet: the policy has no ") + skill_name(skill) + " skill");
  return submit(SkillReq{skill, height.value_or(-1)});
}

uint64_t Session::push(const PushRequest& push) { return submit(PushReq{validated_push(push, "")}); }

uint64_t Session::set_estimator(const std::string& name) {
  int index = estimator_index(name);
  if (index < 0) {
    static const std::vector<std::string> kKnown = {"set", "mlp", "kf", "truth", "none"};
    std::string base = name.substr(0, name.find(':'));
    std::string loaded;
    for (const auto& n : estimator_names_) loaded += (loaded.empty() ? "" : ", ") + n;
    if (std::find(kKnown.begin(), kKnown.end(), base) != kKnown.end())
      throw Unavailable("estimator '" + name + "' is not loaded in this session (loaded: " + loaded + ")");
    throw std::invalid_argument("name: unknown estimator '" + name + "' (loaded: " + loaded + ")");
  }
  return submit(EstimatorRequest{index});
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

uint64_t Session::load_scenario(const nlohmann::json& scenario) {
  ScenarioRequest r = parse_scenario(
      scenario, command_range_,
      [this](const std::string& name) {
        int i = estimator_index(name);
        if (i < 0) throw std::invalid_argument("estimator '" + name + "' is not loaded in this session");
        return i;
      },
      [this](Skill s) { return skill_available(s); });
  return submit(std::move(r));
}

bool Session::wait_applied(uint64_t id, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(queue_mutex_);
  return applied_cv_.wait_for(lock, timeout, [&] { return applied_id_ >= id || stopping_; }) && applied_id_ >= id;
}

// ---- sim thread ---------------------------------------------------------------------------------

void Session::anchor_pacing() {
  anchor_wall_ = Clock::now();
  anchor_sim_ = episode_->sim().time();
}

void Session::run() {
  anchor_pacing();
  rtf_wall_ = anchor_wall_;
  rtf_sim_ = anchor_sim_;
  while (!stopping_) {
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
    auto now = Clock::now();
    double wall = seconds_between(anchor_wall_, now);
    double due = (episode_->sim().time() - anchor_sim_) / speed_;  // wall time the next tick is due
    if (due > wall) {
      auto wake = anchor_wall_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(due));
      std::unique_lock lock(queue_mutex_);
      queue_cv_.wait_until(lock, wake, [&] { return !queue_.empty() || stopping_; });
      continue;
    }
    // More than 0.1 s behind (slow machine, debugger): run on from here rather than in a burst.
    if (wall - due > 0.1) anchor_pacing();
    tick_once();
  }
}

void Session::drain_requests() {
  while (steps_pending_ == 0) {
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

void Session::apply(const Request& request) {
  Sim& sim = episode_->sim();
  if (auto* r = std::get_if<CommandRequest>(&request)) {
    Command c = episode_->command();
    c.vx = r->command.vx, c.vy = r->command.vy, c.yaw_rate = r->command.yaw_rate;
    episode_->set_command(c);
    record_event({{"type", "command"}, {"vx", c.vx}, {"vy", c.vy}, {"yaw_rate", c.yaw_rate}});
    last_event_time_ = sim.time() - episode_start_time_;
    std::snprintf(last_event_.data(), last_event_.size(), "command vx %.2f vy %.2f yaw %.2f", c.vx, c.vy, c.yaw_rate);
  } else if (auto* r = std::get_if<SkillReq>(&request)) {
    Command c = episode_->command();
    if (r->height > 0) c.jump_height = r->height;
    episode_->set_command(c);
    if (options_.skills.request) options_.skills.request(*episode_, r->skill, c.jump_height);
    record_event({{"type", "jump"}, {"skill", skill_name(r->skill)}, {"height", c.jump_height}});
    last_event_time_ = sim.time() - episode_start_time_;
    std::snprintf(last_event_.data(), last_event_.size(), "%s to %.2f m", skill_name(r->skill), c.jump_height);
  } else if (auto* r = std::get_if<PushReq>(&request)) {
    const PushRequest& p = r->push;
    sim.push(to_engine_push(p, sim));
    record_event({{"type", "push"},
                  {p.kind == PushKind::VelocityChange ? "dv" : "force", p.magnitude},
                  {"direction", p.direction},
                  {"duration", p.duration},
                  {"frame", p.world_frame ? "world" : "heading"}});
    last_event_time_ = sim.time() - episode_start_time_;
    std::snprintf(last_event_.data(), last_event_.size(), "push %.1f %s", p.magnitude,
                  p.kind == PushKind::VelocityChange ? "m/s" : "N");
  } else if (auto* r = std::get_if<EstimatorRequest>(&request)) {
    episode_->set_driver(r->index);
    record_event({{"type", "estimator"}, {"name", estimator_names_[r->index]}});
    last_event_time_ = sim.time() - episode_start_time_;
    std::snprintf(last_event_.data(), last_event_.size(), "driver -> %s", estimator_names_[r->index].c_str());
  } else if (auto* r = std::get_if<PauseRequest>(&request)) {
    if (paused_ && !r->paused) {
      anchor_pacing();
      rtf_wall_ = anchor_wall_, rtf_sim_ = anchor_sim_;
    }
    paused_ = r->paused;
    if (paused_) rtf_ = 0;
  } else if (auto* r = std::get_if<StepRequest>(&request)) {
    paused_ = true;
    rtf_ = 0;
    steps_pending_ = r->ticks;
  } else if (auto* r = std::get_if<SpeedRequest>(&request)) {
    speed_ = r->speed;
    anchor_pacing();
  } else if (auto* r = std::get_if<ResetRequest>(&request)) {
    reset_episode(r->seed);
  } else if (auto* r = std::get_if<ScenarioRequest>(&request)) {
    reset_episode(r->seed);
    if (r->driver) {
      episode_->set_driver(*r->driver);
      std::lock_guard lock(out_mutex_);
      scenario_driver_ = estimator_names_[*r->driver];
    }
    scheduled_ = r->events;
    next_scheduled_ = 0;
  }
}

void Session::apply_due_scenario_events() {
  double t = episode_->sim().time() - episode_start_time_;
  while (next_scheduled_ < scheduled_.size() && scheduled_[next_scheduled_].at("t").get<double>() <= t + 1e-9) {
    const auto& event = scheduled_[next_scheduled_++];
    try {
      apply(
          request_from_event(event, command_range_, [this](const std::string& name) { return estimator_index(name); }));
    } catch (const std::exception&) {
      // Checked at load; an event that cannot apply now (e.g. a skill gone) is skipped.
    }
  }
}

void Session::reset_episode(uint64_t seed) {
  episode_->reset(seed, options_.pose, options_.start_state);
  seed_ = seed;
  episode_start_time_ = episode_->sim().time();
  scheduled_.clear();
  next_scheduled_ = 0;
  row_in_episode_ = false;
  last_event_[0] = '\0';
  last_event_time_ = -1;
  {
    std::lock_guard lock(out_mutex_);
    if (status_.last_sample > 0 || pose_seq_ > 0) ++episode_count_;
    samples_.clear();
    scenario_events_ = nlohmann::json::array();
    scenario_driver_ = estimator_names_[episode_->driver()];
    attention_.snapshot.tokens = 0;  // the estimators start a fresh window
  }
  anchor_pacing();
  rtf_wall_ = anchor_wall_, rtf_sim_ = anchor_sim_;
  tick_pose_only();
  publish_status();
}

void Session::record_event(nlohmann::json event) {
  double t = episode_->sim().time() - episode_start_time_;
  event["t"] = std::round(t * 1e4) / 1e4;
  std::lock_guard lock(out_mutex_);
  // A command that replaces one given within the same estimator tick (20 ms) keeps only the
  // later: a joystick sending 100 commands/s would otherwise grow the log without bound, and
  // the scenario replays the same motion either way.
  if (!scenario_events_.empty()) {
    auto& last = scenario_events_.back();
    if (event["type"] == "command" && last["type"] == "command" && event["t"].get<double>() - last["t"].get<double>() < 0.02) {
      event["t"] = last["t"];
      last = std::move(event);
      return;
    }
  }
  scenario_events_.push_back(std::move(event));
}

void Session::tick_pose_only() {
  const Sim& sim = episode_->sim();
  std::lock_guard lock(out_mutex_);
  pose_.seq = ++pose_seq_;
  pose_.time = sim.time();
  pose_.state = episode_->policy().state();
  pose_.qpos.assign(sim.data()->qpos, sim.data()->qpos + sim.model()->nq);
}

void Session::tick_once() {
  bool new_row = episode_->tick();
  const Sim& sim = episode_->sim();
  auto now = Clock::now();
  double window = seconds_between(rtf_wall_, now);
  if (window >= 0.5) {
    rtf_ = std::max(0.0, sim.time() - rtf_sim_) / window;
    rtf_wall_ = now, rtf_sim_ = sim.time();
  }
  tick_pose_only();
  row_in_episode_ = row_in_episode_ || new_row;
  history_due_ -= policy_dt_;
  if (history_due_ <= 1e-9) {  // the first tick at or after each video frame's sim time
    history_due_ += 1.0 / history_->fps();
    record_history();
  }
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
    const std::pair<int, const SetEstimator*>* watched = nullptr;  // the driver if a SET, else the first
    for (const auto& entry : set_estimators_)
      if (!watched || entry.first == s.driver) watched = &entry;
    std::lock_guard lock(out_mutex_);
    if (watched) {
      attention_.estimator = estimator_names_[watched->first];
      attention_.time = s.time;
      attention_.snapshot = watched->second->last_attention();
    }
    s.seq = ++sample_seq_;
    samples_.push_back(std::move(s));
    while (samples_.size() > options_.telemetry_capacity) samples_.pop_front();
    status_.last_sample = sample_seq_;
  }
  publish_status();
  pose_cv_.notify_all();
  if (new_row) samples_cv_.notify_all();
}

void Session::record_history() {
  const Sim& sim = episode_->sim();
  HistoryFrame& f = history_frame_;
  std::copy_n(sim.data()->qpos, f.qpos.size(), f.qpos.begin());
  f.time = sim.time() - episode_start_time_;
  f.episode = episode_count_;
  const TelemetryRow& row = episode_->last_row();
  f.driver = episode_->driver();
  if (row_in_episode_ && f.driver < static_cast<int>(row.estimates.size())) {
    f.row_time = row.time - episode_start_time_;
    f.truth = row.truth;
    f.estimate = row.estimates[static_cast<size_t>(f.driver)];
  } else {
    f.row_time = -1;
  }
  f.state = episode_->policy().state();
  std::snprintf(f.skill_phase.data(), f.skill_phase.size(), "%s", episode_->policy().skill_phase());
  f.command = episode_->command();
  f.reset_triggers = episode_->policy().reset_triggers();
  f.event = last_event_;
  f.event_time = last_event_time_;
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
  s.seed = seed_;
  s.command = episode_->command();
  s.reset_triggers = episode_->policy().reset_triggers();
  s.divergences = sim.divergences();
  {
    std::lock_guard lock(queue_mutex_);
    s.applied_request = applied_id_;
  }
  std::lock_guard lock(out_mutex_);
  s.episode = episode_count_;
  s.last_sample = sample_seq_;
  s.pose_seq = pose_seq_;
  status_ = s;
}

// ---- reads --------------------------------------------------------------------------------------

SessionStatus Session::status() const {
  std::lock_guard lock(out_mutex_);
  return status_;
}

std::vector<TelemetrySample> Session::samples_after(uint64_t after_seq, size_t max) const {
  std::lock_guard lock(out_mutex_);
  std::vector<TelemetrySample> out;
  if (samples_.empty() || samples_.back().seq <= after_seq) return out;
  // Rows are contiguous in seq, so the first wanted one is found by arithmetic.
  uint64_t first_seq = samples_.front().seq;
  size_t begin = after_seq >= first_seq ? static_cast<size_t>(after_seq - first_seq + 1) : 0;
  if (samples_.size() - begin > max) begin = samples_.size() - max;
  out.assign(samples_.begin() + static_cast<std::ptrdiff_t>(begin), samples_.end());
  return out;
}

uint64_t Session::wait_samples(uint64_t after_seq, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(out_mutex_);
  samples_cv_.wait_for(lock, timeout, [&] { return sample_seq_ > after_seq || stopping_; });
  return sample_seq_;
}

PoseSnapshot Session::pose() const {
  std::lock_guard lock(out_mutex_);
  return pose_;
}

std::optional<AttentionReading> Session::attention() const {
  if (set_estimators_.empty()) return std::nullopt;
  std::lock_guard lock(out_mutex_);
  return attention_;
}

uint64_t Session::wait_pose(uint64_t after_seq, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(out_mutex_);
  pose_cv_.wait_for(lock, timeout, [&] { return pose_seq_ > after_seq || stopping_; });
  return pose_seq_;
}

nlohmann::json Session::scenario() const {
  std::lock_guard lock(out_mutex_);
  return {{"format", "set-inspector scenario 1"},
          {"seed", status_.seed},
          {"duration", std::round(status_.scenario_time * 1e3) / 1e3},
          {"randomization", randomization_},
          {"initial", {{"pose", "stand"}, {"state", state_name(options_.start_state)}}},
          {"estimator", scenario_driver_},
          {"events", scenario_events_}};
}

}  // namespace set::session
