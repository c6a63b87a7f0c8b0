#pragma once
// The live session behind the web inspector: one sim thread owns the Episode (and so the sim's
// mjData) and steps it in real time at a chosen speed. Every other thread talks to it through
// this class only: requests go into a queue and apply at tick boundaries; telemetry rows, the
// latest pose (for the renderer) and the status come out as copies taken under short locks.
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "engine/live/session/event_log.h"
#include "engine/live/session/state_history.h"
#include "engine/live/session/telemetry_ring.h"
#include "engine/live/session/wall_clock.h"
#include "engine/robot/episode.h"
#include "engine/scenario/request.h"
#include "engine/scenario/scenario.h"

namespace set::session {

struct SessionOptions {
  uint64_t seed = 1;
  InitialPose pose = InitialPose::Stand;
  StateId start_state = StateId::StandUp;
  double speed = 1.0;
  std::string driver = "truth";
  std::string policy = "model";          // the name of the policy the session is built with
  size_t telemetry_capacity = 50 * 120;  // rows: two minutes at 50 Hz
  // The state history behind the review and "save the last seconds": one entry per estimator tick.
  double history_seconds = 60;
  std::shared_ptr<WallClock> clock;  // what sim time is paced against; null: the steady clock
};

// A request the episode clamped or refused, as the dashboard shows it.
struct RequestNotice {
  double time = -1;   // s of scenario time
  std::string text;   // "jump refused: a skill is already running", "command: vx clamped to [...]"
};

struct SessionStatus {
  double time = 0;
  bool paused = false;
  double speed = 1;
  double real_time_factor = 0;
  std::string state, driver, policy;
  uint64_t seed = 0, episode = 0, last_sample = 0, pose_seq = 0, applied_request = 0;
  Command command;
  int reset_triggers = 0, divergences = 0;
  double scenario_time = 0;  // s since the episode began
  bool reviewed = false;  // an entry of the history under the review cursor, not the live pose (the scenario's clock)
  // The latest notice of this episode (time < 0: none): a request clamped or refused, an
  // estimator fault, or what became of a skill (the policy's report).
  RequestNotice last_notice;
  int notices = 0;  // notices in this episode
  // Estimators whose estimate went non-finite in this episode (held at their last finite value).
  std::vector<std::string> faulted_estimators;
  bool reviewing = false;   // the sim is paused and the dashboard shows the history at review_time
  double review_time = -1;  // s, scenario time of the reviewed entry
};

// A fork: the episode replayed from its seed and events up to a tick of the history, then live.
struct ForkProgress {
  bool active = false;      // replaying now
  bool finished = false;    // the last fork reached its tick
  double until = -1;        // s, scenario time of the tick forked from
  double replayed = 0;      // s of sim time replayed so far
  double wall_seconds = 0;  // wall time the replay took (so far)
  bool identical = false;   // finished: the replayed pose and truth equal the recorded ones bit for bit
  std::string driver;       // the estimator driving after the fork
};

// An attending estimator's attention (SET: its last o_t query, per block and head) at its latest tick.
struct AttentionReading {
  std::string estimator;  // its name in estimator_names()
  double time = 0;        // s, episode time of that tick
  AttentionSnapshot snapshot;
};

struct PoseSnapshot {
  uint64_t seq = 0;  // increments every tick (and every move of the review cursor)
  double time = 0;
  double scenario_time = 0;  // s since the episode began
  bool reviewed = false;     // an entry of the history under the review cursor, not the live pose
  StateId state = StateId::Passive;
  std::vector<double> qpos;
};

// The overlay text of a rendered frame: "t 3.20 s  Locomotion" (live and review alike).
std::string pose_overlay(const PoseSnapshot& pose);

class Session {
 public:
  // Builds an estimator that is not built in (set, mlp, kf, ...): nullptr if it has none (no weights).
  using EstimatorFactory = std::function<std::unique_ptr<Estimator>(const std::string& name, const Episode& episode)>;

  // Builds the episode with the named estimators ("truth" and "none" are built in; others come from
  // factory, and names it cannot build are skipped and listed in missing_estimators()).
  Session(const EngineConfig& engine, const PolicyConfig& policy, const std::vector<std::string>& estimators,
          SessionOptions options, EstimatorFactory factory = {});
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // Another policy the dashboard may switch to (before start()); the constructor's is
  // options.policy. Throws std::invalid_argument for a name given twice.
  void add_policy(const std::string& name, const PolicyConfig& policy);
  std::vector<std::string> policy_names() const;  // the constructor's first, then in the order added

  void start();  // starts the sim thread
  void stop();   // joins it; wakes every waiter
  bool running() const { return running_; }

  // Requests. Each is checked now (std::invalid_argument naming the field, or Unavailable), queued,
  // and applied by the sim thread at the next tick boundary (even while paused). Returns its id.
  uint64_t set_command(double vx, double vy, double yaw_rate);
  uint64_t request_skill(Skill skill, std::optional<double> height);
  uint64_t push(const PushRequest& push);
  uint64_t set_estimator(const std::string& name);
  // The named policy (policy_names()) drives from a new episode at the current seed; std::invalid_argument
  // "name: ..." for a name the session does not have.
  uint64_t set_policy(const std::string& name);
  uint64_t pause();
  uint64_t resume();
  uint64_t step(int ticks = 1);  // pauses, then advances exactly `ticks` policy ticks
  uint64_t set_speed(double speed);
  uint64_t reset(std::optional<uint64_t> seed = std::nullopt);  // nullopt: the current seed again
  // Resets to the scenario's seed, pose and start state and plays its events at their times.
  // Throws ScenarioError naming the key, or Unavailable for a skill or estimator this session lacks.
  uint64_t load_scenario(const nlohmann::json& scenario);
  // True once request id (and every earlier one) has been applied; false at the timeout.
  bool wait_applied(uint64_t id, std::chrono::milliseconds timeout) const;

  const std::vector<std::string>& estimator_names() const { return estimator_names_; }
  const std::vector<std::string>& missing_estimators() const { return missing_estimators_; }
  bool skill_available(Skill skill) const;
  double policy_dt() const { return policy_dt_; }

  SessionStatus status() const;
  // Telemetry rows with seq > after_seq, oldest first, at most max of the newest.
  std::vector<TelemetrySample> samples_after(uint64_t after_seq, size_t max = SIZE_MAX) const;
  // Waits until a row with seq > after_seq exists (or the timeout, or stop); returns the newest seq.
  uint64_t wait_samples(uint64_t after_seq, std::chrono::milliseconds timeout) const;
  PoseSnapshot pose() const;
  // The attention of the driver if it attends (a SET), else of the first loaded estimator that
  // does; nullopt when none does.
  std::optional<AttentionReading> attention() const;
  // Waits until a pose with seq > after_seq exists (or the timeout, or stop); returns the newest seq.
  uint64_t wait_pose(uint64_t after_seq, std::chrono::milliseconds timeout) const;
  // The live session so far (since the last reset) as a scenario: seed, start, driver and timed
  // events; loading it replays the same episode.
  nlohmann::json scenario() const;

  // Review (time travel). Pauses the sim and shows the history entry of this episode nearest to t
  // (nullopt: the one under the cursor, or the newest when not reviewing), moved `step` entries
  // (clamped at the ring's ends): pose() and attention() then answer that entry until a resume,
  // a step, a reset, a scenario or a fork. Throws std::invalid_argument naming "t" for a time
  // outside this episode's entries, Unavailable while a fork replays. Returns the entry.
  HistoryFrame review(std::optional<double> t, int step = 0);
  std::optional<HistoryFrame> reviewed() const;  // the entry under the cursor while reviewing
  HistorySpan review_span() const;               // this episode's entries in the history
  // This episode's entry nearest to t; throws std::invalid_argument naming "t" for a time outside
  // its entries (more than half a tick beyond them) or not finite.
  HistoryFrame history_at(double t) const;
  // Restarts the run from the tick nearest to t of this episode's history: a new episode from
  // the seed with the events before that tick, replayed as fast as the machine goes, then live
  // (unpaused) with `estimator` driving (empty: the driver of the replay). Throws like review(),
  // and std::invalid_argument / Unavailable for the estimator as set_estimator().
  uint64_t fork(double t, const std::string& estimator = "");
  ForkProgress fork_progress() const;

  // The unrandomized model, constant for the session's life: the renderer copies it.
  const mjModel* model() const { return model_.get(); }
  int trunk_body() const { return trunk_body_; }
  // The last history_seconds of sim time, one entry per estimator tick (thread-safe to read).
  const StateHistory& history() const { return *history_; }

 private:
  // Session controls beside the scenario requests.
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
  struct PolicyRequest {
    std::string name;
  };
  struct ForkRequest {
    Scenario replay;        // the episode's start and its events before `until`
    double until = 0;       // s, scenario time of the tick forked from
    uint64_t episode = 0;   // the episode it forks (dropped if a reset came first)
    std::string estimator;  // driving after the fork ("": unchanged)
    HistoryFrame expected;  // the recorded entry at `until`
  };
  using Control = std::variant<Request, PauseRequest, StepRequest, SpeedRequest, ResetRequest, PolicyRequest, Scenario,
                               ForkRequest>;
  struct Queued {
    uint64_t id;
    Control request;
  };

  uint64_t submit(Control request);
  void run();                // the sim thread: run_until_stopped, and a new episode after an error
  void run_until_stopped();  // requests, pacing and ticks until stop()
  // Applies queued requests; stops early after a step request (the ticks come first).
  void drain_requests();
  void apply(const Control& control);
  void apply_request(const Request& request);  // through engine/scenario/apply.h, logged as an event
  void post_notice(double time, std::string text);  // the dashboard's latest notice (scenario time)
  void apply_due_scenario_events();
  void start_scenario(const Scenario& scenario);  // a new episode that plays the scenario's events
  void tick_once();
  void replay_fork_tick();                               // one tick of a fork's replay, unpaced; goes live at its tick
  void leave_review();                                   // sim thread: the live pose again
  // Throws std::invalid_argument naming "t" when t lies outside span (or span is empty).
  void check_in_history(std::optional<double> t, const HistorySpan& span) const;
  void mark(HistoryMark kind, const std::string& text);  // for the next history entry
  // After a tick: a divergence starts a new episode (the sim was put back at rest), a new
  // estimator fault or the policy's new skill report becomes the notice. True when the episode
  // was restarted.
  bool report_after_tick();
  void tick_pose_only();  // publishes the pose without stepping (after a reset)
  void publish_status();
  void reset_episode(uint64_t seed, InitialPose pose, StateId start);
  void anchor_pacing();
  void record_event(const Request& request);
  void record_history();  // one StateHistory entry at each estimator tick
  int estimator_index(const std::string& name) const;
  // Throws Unavailable for a known kind that is not loaded, std::invalid_argument for an unknown name.
  void check_estimator(const std::string& name) const;

  SessionOptions options_;
  std::shared_ptr<WallClock> clock_;
  std::unique_ptr<Episode> episode_;  // the sim thread's alone once start() ran
  ModelPtr model_;
  int trunk_body_ = 0;
  double policy_dt_ = 0.002;
  std::vector<std::string> estimator_names_, missing_estimators_;
  std::vector<double*> latency_slots_;  // each estimator wrapper's last update() time, µs
  std::vector<double> latency_us_;
  std::vector<std::pair<int, const Estimator*>> attending_;  // (index, estimator) of each that reports attention
  CommandRange command_range_;
  bool randomization_ = true;
  std::vector<std::pair<std::string, PolicyConfig>> policies_;  // by name; fixed once started
  std::vector<Skill> skills_;                                   // what the driving policy has (under out_mutex_)
  std::string policy_name_;                                     // the driving policy (sim thread)

  // Sim-thread state (touched only by the sim thread once running).
  bool paused_ = false;
  double speed_ = 1;
  int steps_pending_ = 0;
  uint64_t step_request_id_ = 0;
  WallClock::time_point anchor_wall_, rtf_wall_;
  double anchor_sim_ = 0, rtf_sim_ = 0, rtf_ = 0;
  uint64_t seed_ = 0, episode_count_ = 0, pose_seq_ = 0;
  double episode_start_time_ = 0;
  InitialPose initial_pose_ = InitialPose::Stand;  // how this episode started
  StateId start_state_ = StateId::StandUp;
  std::vector<TimedRequest> scheduled_;  // a loaded scenario's events, in time order
  size_t next_scheduled_ = 0;
  std::unique_ptr<StateHistory> history_;
  HistoryFrame history_frame_;  // filled in place each estimator tick (sized once)
  uint8_t pending_marks_ = 0;   // HistoryMark bits for the next entry
  std::array<char, 96> pending_mark_text_{};
  std::optional<ForkRequest> fork_;  // the fork replaying now
  std::chrono::steady_clock::time_point fork_started_;
  std::array<char, 64> last_event_{};  // the latest request applied, for the saved clips' overlay
  double last_event_time_ = -1;

  // The request queue.
  mutable std::mutex queue_mutex_;
  mutable std::condition_variable queue_cv_, applied_cv_;
  std::deque<Queued> queue_;
  uint64_t next_id_ = 0, applied_id_ = 0;

  // What the other threads read.
  mutable std::mutex out_mutex_;
  mutable std::condition_variable pose_cv_;
  SessionStatus status_;
  PoseSnapshot pose_;
  RequestNotice last_notice_;
  int notices_ = 0;
  size_t faults_noticed_ = 0;  // of the episode's estimator_faults()
  int skill_reports_noticed_ = 0;  // the policy's skill_report().seq already posted
  std::optional<HistoryFrame> review_;  // the reviewed entry (written by review() and the sim thread)
  ForkProgress fork_progress_;

  TelemetryRing telemetry_;
  EventLog events_;  // this episode so far: its start, its driver and its requests
  std::atomic<bool> running_{false}, stopping_{false};
  std::thread thread_;
};

}  // namespace set::session
