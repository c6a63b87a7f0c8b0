#include "engine/lab/collect/collector.h"

#include <cmath>
#include <numbers>
#include <deque>
#include <exception>
#include <stdexcept>

#include "common/output_path.h"
#include "common/parallel_for.h"
#include "common/progress_bar.h"
#include "common/provenance.h"
#include "common/random.h"
#include "engine/lab/evaluation/tracking_meter.h"
#include "engine/lab/evaluation/trials.h"
#include "engine/policy/skill_table.h"
#include "engine/scenario/apply.h"
#include "engine/robot/estimator_factory.h"
#include "engine/robot/tasks.h"
#include "estimator/io/npy.h"

namespace set {

CollectSetup load_collect_setup(const std::filesystem::path& root) {
  CollectSetup setup;
  setup.engine = load_engine_config(root);
  setup.policy = policy_config_for(setup.engine);
  return setup;
}

namespace fs = std::filesystem;

namespace {

// Stride-averaged true velocity against the command (as the Policy I trials measure tracking).
class TrackingAverager {
 public:
  explicit TrackingAverager(int window) : window_(std::max(1, window)) {}
  void restart() { samples_.clear(); }
  // Returns true and the stride mean once the window is full.
  bool add(const std::array<double, 3>& v, std::array<double, 3>& mean) {
    samples_.push_back(v);
    if (static_cast<int>(samples_.size()) > window_) samples_.pop_front();
    if (static_cast<int>(samples_.size()) < window_) return false;
    mean = {};
    for (const auto& s : samples_)
      for (int i = 0; i < 3; ++i) mean[i] += s[i] / window_;
    return true;
  }

 private:
  int window_;
  std::deque<std::array<double, 3>> samples_;
};

void append(std::vector<float>& to, const double* values, int count) {
  for (int i = 0; i < count; ++i) to.push_back(static_cast<float>(values[i]));
}

// A shadow estimator that keeps the IMU extension each tick hands the estimators.
class ImuRecorder : public Estimator {
 public:
  explicit ImuRecorder(ImuRows& rows) : rows_(rows) {}
  void reset() override {}
  Privileged update(const Observation&, const ImuExtension& imu) override {
    rows_.append(imu);
    return {};
  }
  std::string_view name() const override { return "imu-recorder"; }

 private:
  ImuRows& rows_;
};

void add_driver(Episode& episode, const CollectSetup& setup, const std::string& driver) {
  add_estimators(episode, {driver}, setup.engine.root);
  episode.set_driver(0);
}

nlohmann::json observation_layout() {
  return nlohmann::json::array({
      {{"name", "omega"}, {"offset", Observation::kOmega}, {"size", 3}, {"unit", "rad/s"}},
      {{"name", "projected_gravity"}, {"offset", Observation::kGravity}, {"size", 3}, {"unit", "1"}},
      {{"name", "q"}, {"offset", Observation::kQ}, {"size", 12}, {"unit", "rad"}},
      {{"name", "qd"}, {"offset", Observation::kQd}, {"size", 12}, {"unit", "rad/s"}},
      {{"name", "feet"}, {"offset", Observation::kFeet}, {"size", 12}, {"unit", "m"}},
      {{"name", "cmd"}, {"offset", Observation::kCmd}, {"size", 5},
       {"unit", "vx m/s, vy m/s, yaw rate rad/s, jump height m, jump signal"}},
  });
}

// The apex targets each available skill accepts (skill segments draw from their own skill's range).
nlohmann::json skill_height_ranges(const PolicyConfig& p) {
  nlohmann::json j = nlohmann::json::object();
  for (Skill s : all_skills())
    if (const auto range = skill_entry(s).height_range(p)) j[skill_name(s)] = *range;
  return j;
}

// A knockdown of the design: a sideways shove to the left (side +1) or right (-1) with its lift,
// of `force` N, in the heading frame; validated as every push is (its direction normalized, its
// impulse within the limit).
PushRequest knockdown_push(const CollectConfig& design, double side, double force) {
  PushRequest push;
  push.kind = PushKind::Force;
  push.magnitude = force;
  push.direction = {0.0, side, design.knockdown_lift};
  push.duration = design.knockdown_duration;
  return validated_push(push, "knockdowns: ");
}

}  // namespace

CollectOptions collect_options(const fs::path& root) {
  CollectOptions options;
  options.design = collect_config(root);
  options.seconds = options.design.default_seconds;
  options.stand_up = options.design.default_stand_up;
  return options;
}

uint64_t collect_episode_seed(const std::string& task_flag, uint64_t seed, int index) {
  return derive_seed("collect-" + task_flag, seed, static_cast<uint64_t>(index));
}

SkillAvailable policy_skills(const PolicyConfig& config) {
  auto policy = std::make_shared<const Policy>(config);
  return [policy](Skill skill) { return policy->skill_available(skill); };
}

EpisodeRecording record_episode(const CollectSetup& setup, const CollectOptions& options, const std::string& task,
                                uint64_t episode_seed, const EpisodeHook& hook) {
  const Skill skill = task_skill(task);
  if (skill != Skill::None && !policy_skills(setup.policy)(skill))
    throw TaskUnavailable("task '" + task + "': the policy has no " + task + " skill (configs/skills/" + task +
                          ".json is missing)");
  EpisodeRecording rec;
  rec.task = task;
  rec.seed = episode_seed;
  const int estimator_hz = setup.engine.sim.estimator_hz;
  rec.imu.samples_per_row = std::min(kMaxImuSamples, setup.engine.sim.physics_hz / estimator_hz);
  rec.imu.dt = 1.0 / setup.engine.sim.physics_hz;
  Episode episode(setup.engine, setup.policy);
  add_driver(episode, setup, options.driver);
  episode.add_estimator(std::make_unique<ImuRecorder>(rec.imu));
  if (hook) hook(episode);
  episode.reset(episode_seed, InitialPose::Stand, options.stand_up ? StateId::StandUp : StateId::Locomotion);

  rec.planned_rows = static_cast<int64_t>(std::ceil(options.seconds * estimator_hz - 1e-9));
  Rng commands(derive_seed("collect-commands", episode_seed, 0));
  Rng pushes(derive_seed("collect-pushes", episode_seed, 0));
  Rng knockdowns(derive_seed("collect-knockdowns", episode_seed, 0));
  const CommandRange& range = setup.policy.command_range;
  const FallRule& fall = trial_rules(setup.engine.root).fall;
  const double h_walk = setup.policy.stand.h_walk;
  const int gyro_z = episode.sim().index().gyro_adr + 2;
  TrackingAverager tracking(stride_ticks(setup.policy.locomotion, estimator_hz));
  const double walks_at = options.stand_up ? setup.policy.stand.stand_up_time + setup.policy.stand.stand_settle_time : 0;
  double next_change = walks_at, changed_at = walks_at, skill_at = -1, skill_height = -1;
  const bool flip = is_flip(skill);
  const CollectConfig& design = options.design;
  int driver = episode.driver();
  double push_at = -1;  // s: when pending_push applies; < 0: none pending
  PushRequest pending_push;
  double knockdown_at = -1;  // s: when pending_knockdown applies; < 0: none pending
  PushRequest pending_knockdown;

  const long policy_ticks = rec.planned_rows * setup.engine.sim.policy_per_estimator();
  for (long tick = 0; tick < policy_ticks; ++tick) {  // counted, not timed: no extra row from rounding
    const double t = episode.sim().time();
    if (t >= next_change) {  // a new command segment
      // The order of the draws is part of the dataset format: a walk segment draws
      // (stand?, vx, vy, yaw rate, hold), so a seed keeps giving the same episodes.
      Command c;
      if (skill != Skill::None) {  // run, then ask for the skill once
        c.vx = commands.uniform(design.skill_run_speed[0], design.skill_run_speed[1]);
        c.vy = commands.uniform(-design.skill_vy, design.skill_vy);
        c.yaw_rate = commands.uniform(-design.skill_yaw_rate, design.skill_yaw_rate);
        if (flip) c.vy = c.yaw_rate = 0;  // drawn all the same: the draw order stays the format's
        const auto heights = episode.policy().height_range(skill);  // the skill's own targets
        c.jump_height = commands.uniform(heights[0], heights[1]);
      } else if (commands.uniform() >= design.zero_command_probability) {
        c.vx = commands.uniform(range.vx_lo, range.vx_hi);
        c.vy = commands.uniform(-range.vy, range.vy);
        c.yaw_rate = commands.uniform(-range.yaw_rate, range.yaw_rate);
      }
      CommandRequest segment{c, std::nullopt};
      if (skill != Skill::None) segment.jump_height = skill_height = c.jump_height;  // cmd[3] in the run-up too
      apply(episode, segment, {});
      double hold = commands.uniform(design.hold_seconds[0], design.hold_seconds[1]);
      if (skill != Skill::None) {
        const double after = flip ? design.flip_request_after : design.skill_request_after;
        hold = std::max(hold, flip ? design.flip_segment_min : design.skill_segment_min);
        skill_at = t + commands.uniform(after, std::max(after, hold - design.skill_request_margin));
      }
      changed_at = t;
      next_change = t + hold;
      tracking.restart();
      if (skill == Skill::None && pushes.uniform() < design.push_probability) {  // in the middle of the segment
        const double at = t + hold * pushes.uniform(design.push_at[0], design.push_at[1]);
        const double speed = pushes.uniform(design.push_speed[0], design.push_speed[1]);
        const double angle = pushes.uniform(-std::numbers::pi, std::numbers::pi);
        PushRequest push;  // a velocity change in world axes, applied at the first tick from `at` on
        push.magnitude = speed;
        push.direction = {std::cos(angle), std::sin(angle), 0.0};
        push.duration = design.push_duration;
        push.world_frame = true;
        pending_push = push;
        push_at = at;
      }
      if (skill == Skill::None && design.knockdown_probability > 0 &&
          knockdowns.uniform() < design.knockdown_probability) {
        knockdown_at = t + hold * knockdowns.uniform(design.knockdown_at[0], design.knockdown_at[1]);
        const double force = knockdowns.uniform(design.knockdown_force[0], design.knockdown_force[1]);
        pending_knockdown = knockdown_push(design, knockdowns.uniform() < 0.5 ? -1.0 : 1.0, force);
      }
    }
    if (knockdown_at >= 0 && t >= knockdown_at) {
      const std::string refused = apply(episode, pending_knockdown, {}).reason;
      const auto& d = pending_knockdown.direction;
      rec.knockdowns.push_back({{"time", t},
                                {"force", {pending_knockdown.magnitude * d[0], pending_knockdown.magnitude * d[1],
                                           pending_knockdown.magnitude * d[2]}},
                                {"frame", "heading"},
                                {"accepted", refused.empty()}});
      knockdown_at = -1;
    }
    if (push_at >= 0 && t >= push_at) {
      apply(episode, pending_push, {});
      const double speed = pending_push.magnitude;
      const std::array<double, 3> dv{speed * pending_push.direction[0], speed * pending_push.direction[1], 0.0};
      rec.pushes.push_back({{"time", t}, {"dv", dv}});
      push_at = -1;
    }
    if (skill_at >= 0 && t >= skill_at) {
      const std::string refused = apply(episode, SkillRequest{skill, skill_height}, {}).reason;
      ++rec.skill_requests;
      rec.skills_accepted += refused.empty();
      rec.skills.push_back({{"time", t}, {"height", skill_height}, {"accepted", refused.empty()}, {"reason", refused}});
      skill_at = -1;
    }
    const bool row = episode.tick();
    if (episode.diverged() || episode.driver_faulted()) {  // the episode ends there, like a fall
      rec.diverged = episode.diverged();
      rec.estimator_fault = episode.driver_faulted();
      rec.fell = true;
      rec.fell_at = t;
      break;
    }
    if (row) {
      const TelemetryRow& r = episode.last_row();
      if (r.reset_triggered) {
        ++rec.reset_triggers;
        if (r.truth.h > h_walk) ++rec.false_resets;
      }
      append(rec.obs, r.observation.values.data(), kObsDim);
      const auto truth = r.truth.as_array(), estimate = r.estimates[driver].as_array();
      append(rec.priv, truth.data(), kPrivDim);
      append(rec.estimate, estimate.data(), kPrivDim);
      for (int k = 0; k < kPrivDim; ++k) rec.estimate_sq[k] += (estimate[k] - truth[k]) * (estimate[k] - truth[k]);
      rec.time.push_back(static_cast<float>(r.time));
      const double cmd[4] = {r.command.vx, r.command.vy, r.command.yaw_rate, r.command.jump_height};
      append(rec.command, cmd, 4);
      for (bool c : r.contacts) rec.contacts.push_back(c ? 1.f : 0.f);
      rec.state.push_back(static_cast<int64_t>(r.state));
      ++rec.rows;
      std::array<double, 3> mean{};
      const std::array<double, 3> v{r.truth.vx, r.truth.vy, episode.sim().data()->sensordata[gyro_z]};
      if (tracking.add(v, mean) && r.time - changed_at >= design.tracking_after) {
        const double err[3] = {mean[0] - r.command.vx, mean[1] - r.command.vy, mean[2] - r.command.yaw_rate};
        for (int i = 0; i < 3; ++i) rec.tracking_sq[i] += err[i] * err[i];
        ++rec.tracking_count;
      }
    }
    const bool reset_policy_takes_over = options.keep_falls && row && episode.last_row().reset_triggered;
    if (!rec.fell && (reset_policy_takes_over || has_fallen_outside_skill(episode, fall))) {
      rec.fell = true;
      rec.fell_at = episode.sim().time();
    }
    if (rec.fell && (!options.keep_falls || reset_policy_takes_over)) break;
  }
  rec.imu.truncate(rec.rows);  // a tick that diverged reached the recorder but not the rows
  if (!options.imu) {
    rec.imu.imu = {};
    rec.imu.stance_phase = {};
  }
  return rec;
}

void validate_collect_options(const CollectOptions& o, const SkillAvailable& available) {
  select_tasks(o.task, available);  // unknown or unavailable task
  if (o.episodes < 1) throw std::invalid_argument("episodes must be at least 1, got " + std::to_string(o.episodes));
  if (!(o.seconds > 0)) throw std::invalid_argument("seconds per episode must be positive");
  if (o.threads < 1) throw std::invalid_argument("threads must be at least 1");
  if (o.design.knockdown_probability > 0) knockdown_push(o.design, 1, o.design.knockdown_force[1]);  // the strongest
  if (!(o.design.hold_seconds[0] > 0 && o.design.hold_seconds[1] >= o.design.hold_seconds[0]))
    throw std::invalid_argument("command hold range must be positive and increasing");
}

std::vector<EpisodeRecording> record_episodes(const CollectSetup& setup, const CollectOptions& options,
                                              const EpisodeHook& hook, std::string* note) {
  const SkillAvailable available = policy_skills(setup.policy);
  validate_collect_options(options, available);
  const TaskSelection selection = select_tasks(options.task, available);
  if (note) *note = selection.note;
  const std::vector<int> mine = options.shard.items(options.episodes);
  std::vector<EpisodeRecording> recordings(mine.size());
  ProgressBar bar(options.progress, "collect " + options.task, static_cast<long>(mine.size()));
  parallel_for(static_cast<int>(mine.size()), options.threads, [&](int j) {
    const int i = mine[j];
    const std::string& task = selection.tasks[i % selection.tasks.size()];
    recordings[j] = record_episode(setup, options, task, collect_episode_seed(options.task, options.seed, i), hook);
    recordings[j].index = i;
    bar.advance(1, recordings[j].fell ? "(a fall)" : "");
  });
  return recordings;
}

Collection collect(const CollectSetup& setup, const CollectOptions& options, const EpisodeHook& hook,
                   std::string* note) {
  if (!options.shard.whole()) throw std::invalid_argument("collect: a shard is recorded with record_episodes");
  return assemble_collection(setup, options, record_episodes(setup, options, hook, note));
}

namespace {

// A recording's counts, added to the summary (an empty episode's too).
void count_episode(const EpisodeRecording& r, CollectSummary& s) {
  ++s.episodes;
  s.falls += r.fell;
  s.diverged += r.diverged;
  s.estimator_faults += r.estimator_fault;
  s.pushes += static_cast<int>(r.pushes.size());
  s.knockdowns += static_cast<int>(r.knockdowns.size());
  s.skill_requests += r.skill_requests;
  s.skills_accepted += r.skills_accepted;
  s.reset_triggers += r.reset_triggers;
  s.false_resets += r.false_resets;
  s.rows_cut += r.rows_cut();
}

// A recording's rows, appended to the collection's arrays as its next episode.
void append_rows(const EpisodeRecording& r, Collection& c) {
  Dataset& d = c.dataset;
  d.obs.insert(d.obs.end(), r.obs.begin(), r.obs.end());
  d.priv.insert(d.priv.end(), r.priv.begin(), r.priv.end());
  c.estimate.insert(c.estimate.end(), r.estimate.begin(), r.estimate.end());
  c.time.insert(c.time.end(), r.time.begin(), r.time.end());
  c.command.insert(c.command.end(), r.command.begin(), r.command.end());
  c.contacts.insert(c.contacts.end(), r.contacts.begin(), r.contacts.end());
  c.state.insert(c.state.end(), r.state.begin(), r.state.end());
  c.imu.imu.insert(c.imu.imu.end(), r.imu.imu.begin(), r.imu.imu.end());
  c.imu.stance_phase.insert(c.imu.stance_phase.end(), r.imu.stance_phase.begin(), r.imu.stance_phase.end());
}

// The episode's entry in meta.json's "episodes".
nlohmann::json episode_meta(const EpisodeRecording& r) {
  return {{"seed", r.seed},
          {"task", r.task},
          {"rows", r.rows},
          {"fell", r.fell},
          {"fell_at", r.fell ? nlohmann::json(r.fell_at) : nlohmann::json(nullptr)},
          {"diverged", r.diverged},
          {"estimator_fault", r.estimator_fault},
          {"rows_cut_after_fall", r.rows_cut()},
          {"reset_triggers", r.reset_triggers},
          {"pushes", r.pushes},
          {"knockdowns", r.knockdowns},
          {"skills", r.skills}};
}

// The stride-averaged tracking RMSE and the driver's estimate RMSE per target, over every
// recording (s.rows: the rows kept).
void set_rmse(const std::vector<EpisodeRecording>& recordings, CollectSummary& s) {
  std::array<double, 3> tracking_sq{};
  long tracking_count = 0;
  std::array<double, 4> estimate_sq{};
  for (const auto& r : recordings) {
    for (int i = 0; i < 3; ++i) tracking_sq[i] += r.tracking_sq[i];
    tracking_count += r.tracking_count;
    for (int k = 0; k < 4; ++k) estimate_sq[k] += r.estimate_sq[k];
  }
  for (int i = 0; i < 3; ++i) s.tracking_rmse[i] = tracking_count ? std::sqrt(tracking_sq[i] / tracking_count) : 0;
  for (int k = 0; k < 4; ++k) s.estimate_rmse[k] = s.rows ? std::sqrt(estimate_sq[k] / s.rows) : 0;
}

// What the walk segments' commands are drawn from.
nlohmann::json command_design_json(const CommandRange& range, const CollectConfig& design) {
  return {{"vx", {range.vx_lo, range.vx_hi}},
          {"vy", {-range.vy, range.vy}},
          {"yaw_rate", {-range.yaw_rate, range.yaw_rate}},
          {"hold_seconds", design.hold_seconds},
          {"zero_command_probability", design.zero_command_probability}};
}

nlohmann::json push_design_json(const CollectConfig& design) {
  return {{"probability_per_segment", design.push_probability},
          {"speed", design.push_speed},
          {"duration", design.push_duration},
          {"at", design.push_at},
          {"episodes", "walk only"}};
}

nlohmann::json knockdown_design_json(const CollectConfig& design) {
  return {{"probability_per_segment", design.knockdown_probability},
          {"force", design.knockdown_force},
          {"direction", "heading frame (0, ±1, lift), normalized"},
          {"lift", design.knockdown_lift},
          {"duration", design.knockdown_duration},
          {"at", design.knockdown_at},
          {"episodes", "walk only"}};
}

// What the skill episodes' segments are drawn from, and when they ask for the skill.
nlohmann::json skill_segment_json(const PolicyConfig& policy, const CollectConfig& design) {
  return {{"run_speed", design.skill_run_speed},
          {"vy", {-design.skill_vy, design.skill_vy}},
          {"yaw_rate", {-design.skill_yaw_rate, design.skill_yaw_rate}},
          {"height_range", skill_height_ranges(policy)},
          {"request_after", design.skill_request_after},
          {"request_margin", design.skill_request_margin},
          {"min_seconds", design.skill_segment_min},
          {"flips",
           {{"vy", 0},
            {"yaw_rate", 0},
            {"request_after", design.flip_request_after},
            {"min_seconds", design.flip_segment_min}}}};
}

// What each array of the dataset holds (the estimate's entry is added when a learned estimator drove).
nlohmann::json array_descriptions(bool imu) {
  nlohmann::json arrays = {
      {"obs", "rows x 47 float32: o as the estimators saw it (noisy; cmd as it stood after the previous tick)"},
      {"priv", "rows x 4 float32: truth o' = (h, vx, vy, vz)"},
      {"episode_start", "episodes int64: first row of each episode"},
      {"time", "rows x 1 float32: s since the episode start"},
      {"command", "rows x 4 float32: vx, vy, yaw rate, jump height of the command"},
      {"state", "rows uint8: the policy FSM state (state_names)"},
      {"contacts", "rows x 4 uint8: true foot contacts FR, FL, RR, RL, 0 or 1 (metrics only)"}};
  if (imu) {
    arrays["imu"] =
        "rows x (1 + 6 k) float32: the IMU extension the estimators saw: sample count, then k samples of "
        "(gyro xyz rad/s, accelerometer xyz m/s^2), body frame, noisy, zero-padded";
    arrays["stance_phase"] = "rows x 4 float32: the policy's planned stance phase per leg (0..1 stance, -1 swing)";
  }
  return arrays;
}

// meta.json: how the dataset was made (design, configs, revision), its counts and its layout.
nlohmann::json dataset_meta(const CollectSetup& setup, const CollectOptions& options, const TaskSelection& selection,
                            const nlohmann::json& seeds, const nlohmann::json& episode_info, const Collection& c) {
  const EngineConfig& e = setup.engine;
  const CollectSummary& s = c.summary;
  const GitRevision git = git_revision(setup.engine.root);
  nlohmann::json policy_files = nlohmann::json::array();
  for (const auto& f : policy_config_files(setup.engine.root)) policy_files.push_back(f.generic_string());
  std::vector<std::string> state_names;
  for (int id = 0; id <= static_cast<int>(StateId::Skill); ++id) state_names.push_back(state_name(static_cast<StateId>(id)));
  return {
      {"format", "set-inspector dataset 1"},
      {"task", options.task},
      {"tasks_missing", selection.note},
      {"driver", options.driver},
      {"seed", options.seed},
      {"seed_purpose", "collect-" + options.task},
      {"episode_seeds", seeds},
      {"seconds_per_episode", options.seconds},
      {"start", options.stand_up ? "stand_up" : "locomotion"},
      {"rates",
       {{"physics_hz", e.sim.physics_hz}, {"policy_hz", e.sim.policy_hz}, {"estimator_hz", e.sim.estimator_hz}}},
      {"noise", sensor_config_json(e.sensors)},
      {"randomization",
       {{"enabled", e.randomization.enabled},
        {"friction", e.randomization.friction},
        {"payload_mass", e.randomization.payload_mass},
        {"payload_com_shift", e.randomization.payload_com_shift},
        {"motor_strength", e.randomization.motor_strength},
        {"pd_gain_scale", e.randomization.pd_gain_scale},
        {"gyro_bias", e.randomization.gyro_bias},
        {"accel_bias", e.randomization.accel_bias}}},
      {"commands", command_design_json(setup.policy.command_range, options.design)},
      {"pushes", push_design_json(options.design)},
      {"knockdowns", knockdown_design_json(options.design)},
      {"after_fall", options.keep_falls ? "kept" : "cut"},
      {"skill_segments", skill_segment_json(setup.policy, options.design)},
      {"git_revision", git.commit},
      {"git_dirty", git.dirty},
      {"policy", setup.policy_name},
      {"policy_config_hash", policy_config_hash(setup.engine.root)},
      {"policy_config_files", policy_files},
      {"config_file_hashes", config_file_hashes(setup.engine.root)},
      {"counts",
       {{"episodes", s.episodes},
        {"rows", s.rows},
        {"falls", s.falls},
        {"diverged", s.diverged},
        {"estimator_faults", s.estimator_faults},
        {"rows_cut_after_fall", s.rows_cut},
        {"empty_episodes_dropped", s.empty_dropped},
        {"pushes", s.pushes},
        {"knockdowns", s.knockdowns},
        {"skill_requests", s.skill_requests},
        {"skills_accepted", s.skills_accepted},
        {"reset_triggers", s.reset_triggers},
        {"false_resets", s.false_resets}}},
      {"episodes", episode_info},
      {"obs_layout", observation_layout()},
      {"priv_names", {"h", "vx", "vy", "vz"}},
      {"priv_definition", "h: world z of the trunk CoM (m); v: trunk-CoM velocity in the trunk frame (m/s)"},
      {"state_names", state_names},
      {"arrays", array_descriptions(options.imu)},
      {"imu_recorded", options.imu},
      {"imu_samples_per_row", c.imu.samples_per_row},
      {"imu_dt", c.imu.dt},
  };
}

// The collection of the recordings: its index, meta and summary, and its rows when with_rows.
Collection make_collection(const CollectSetup& setup, const CollectOptions& options,
                           const std::vector<EpisodeRecording>& recordings, bool with_rows) {
  const TaskSelection selection = select_tasks(options.task, policy_skills(setup.policy));
  Collection c;
  Dataset& d = c.dataset;
  CollectSummary& s = c.summary;
  nlohmann::json episode_info = nlohmann::json::array(), seeds = nlohmann::json::array();
  for (const auto& r : recordings) {
    count_episode(r, s);
    if (r.rows == 0) {
      ++s.empty_dropped;
      continue;
    }
    d.episode_start.push_back(s.rows);
    d.episode_tasks.push_back(r.task);
    c.imu.samples_per_row = r.imu.samples_per_row;
    c.imu.dt = r.imu.dt;
    if (with_rows) append_rows(r, c);
    s.rows += r.rows;
    seeds.push_back(r.seed);
    episode_info.push_back(episode_meta(r));
  }
  set_rmse(recordings, s);
  if (d.episode_start.empty()) throw std::runtime_error("collect: every episode was empty (a fall at the first tick)");

  d.meta = dataset_meta(setup, options, selection, seeds, episode_info, c);
  if (options.driver != "truth") {
    d.meta["arrays"]["estimate"] = "rows x 4 float32: the driver's estimate of o'";
    d.meta["driver_estimate_rmse"] = {{"h", s.estimate_rmse[0]}, {"vx", s.estimate_rmse[1]},
                                      {"vy", s.estimate_rmse[2]}, {"vz", s.estimate_rmse[3]}};
  } else {
    c.estimate.clear();
  }
  d.meta["tracking_rmse"] = {{"vx", s.tracking_rmse[0]}, {"vy", s.tracking_rmse[1]}, {"yaw_rate", s.tracking_rmse[2]}};
  return c;
}

}  // namespace

Collection assemble_collection(const CollectSetup& setup, const CollectOptions& options,
                               const std::vector<EpisodeRecording>& recordings) {
  return make_collection(setup, options, recordings, true);
}

Collection collection_index(const CollectSetup& setup, const CollectOptions& options,
                            const std::vector<EpisodeRecording>& recordings) {
  return make_collection(setup, options, recordings, false);
}

std::vector<uint8_t> contacts_bytes(const std::vector<float>& contacts) {
  std::vector<uint8_t> bytes(contacts.size());
  for (size_t i = 0; i < contacts.size(); ++i) bytes[i] = contacts[i] != 0.f ? 1 : 0;
  return bytes;
}

std::vector<uint8_t> state_bytes(const std::vector<int64_t>& state) {
  std::vector<uint8_t> bytes(state.size());
  for (size_t i = 0; i < state.size(); ++i) {
    if (state[i] < 0 || state[i] > 255) throw std::logic_error("collect: a policy state outside 0..255");
    bytes[i] = static_cast<uint8_t>(state[i]);
  }
  return bytes;
}

DatasetWriter::DatasetWriter(const fs::path& out, bool replace) : out_(out), replace_(replace) {
  if (out.empty()) throw std::invalid_argument("--out is empty");
  tmp_ = out;
  tmp_ += ".tmp";
  std::error_code ec;
  if (fs::exists(out, ec) && !replace)
    throw std::runtime_error(out.string() + ": already exists (choose another --out, or --force to replace it)");
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw std::runtime_error(out.string() + ": exists and is not a directory");
  check_output_folder(out);  // its parent must exist: a typo in --out creates no tree of folders
  fs::remove_all(tmp_, ec);  // a stale one from an interrupted run
  if (!fs::create_directory(tmp_, ec) || ec)
    throw std::runtime_error(tmp_.string() + ": cannot create the output directory" + (ec ? ": " + ec.message() : ""));
  const fs::path probe = tmp_ / ".write-test";
  {
    std::FILE* f = std::fopen(probe.c_str(), "wb");
    if (!f) throw std::runtime_error(tmp_.string() + ": not writable");
    std::fclose(f);
  }
  fs::remove(probe, ec);
}

DatasetWriter::~DatasetWriter() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void DatasetWriter::commit(const Collection& c) {
  const Dataset& d = c.dataset;
  save_dataset(tmp_, d);
  const int64_t n = d.rows();
  if (!c.estimate.empty()) write_npy(tmp_ / "estimate.npy", c.estimate.data(), n, 4);
  write_npy(tmp_ / "time.npy", c.time.data(), n, 1);
  write_npy(tmp_ / "command.npy", c.command.data(), n, 4);
  write_npy(tmp_ / "contacts.npy", contacts_bytes(c.contacts).data(), n, 4);
  write_npy(tmp_ / "state.npy", state_bytes(c.state));
  if (c.imu.rows() > 0) {
    write_npy(tmp_ / "imu.npy", c.imu.imu.data(), n, 1 + 6 * static_cast<int64_t>(c.imu.samples_per_row));
    write_npy(tmp_ / "stance_phase.npy", c.imu.stance_phase.data(), n, kNumLegs);
  }
  std::error_code ec;
  if (replace_ && fs::exists(out_, ec)) fs::remove_all(out_);
  fs::rename(tmp_, out_);
  committed_ = true;
}

void DatasetWriter::commit_streamed(const Collection& index,
                                    const std::function<void(const fs::path& tmp)>& write_arrays) {
  const Dataset& d = index.dataset;
  write_arrays(tmp_);
  write_dataset_meta(tmp_, d.meta, d.obs_dim, d.priv_dim, index.summary.rows, d.episode_tasks);
  std::error_code ec;
  if (replace_ && fs::exists(out_, ec)) fs::remove_all(out_);
  fs::rename(tmp_, out_);
  committed_ = true;
}

}  // namespace set
