#pragma once
// The live session behind the web inspector: one sim thread owns the Episode (and so the sim's
// mjData) and steps it in real time at a chosen speed. Every other thread talks to it through
// this class only: requests go into a queue and apply at tick boundaries; telemetry rows, the
// latest pose (for the renderer) and the status come out as copies taken under short locks.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "engine/live/session/event_log.h"
#include "engine/live/session/fork_replay.h"
#include "engine/live/session/history_recorder.h"
#include "engine/live/session/loaded_estimators.h"
#include "engine/live/session/notices.h"
#include "engine/live/session/pacing.h"
#include "engine/live/session/policy_roster.h"
#include "engine/live/session/published_state.h"
#include "engine/live/session/request_queue.h"
#include "engine/live/session/state_history.h"
#include "engine/live/session/telemetry_ring.h"
#include "engine/live/session/wall_clock.h"
#include "engine/robot/episode.h"
#include "engine/scenario/player.h"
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

// An attending estimator's attention (SET: its last o_t query, per block and head) at its latest tick.
struct AttentionReading {
  std::string estimator;  // its name in estimator_names()
  double time = 0;        // s, episode time of that tick
  AttentionSnapshot snapshot;
};

// The overlay text of a rendered frame: "t 3.20 s  Locomotion" (live and review alike).
std::string pose_overlay(const PoseSnapshot& pose);

class Session {
 public:
  // Builds an estimator that is not built in (set, mlp, kf, ...): nullptr if it has none (no weights).
  using EstimatorFactory = LoadedEstimators::Factory;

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

  const std::vector<std::string>& estimator_names() const { return estimators_.names(); }
  const std::vector<std::string>& missing_estimators() const { return estimators_.missing(); }
  bool skill_available(Skill skill) const;
  // The apex targets (m) of a skill of the driving policy; nullopt where it lacks the skill.
  std::optional<std::array<double, 2>> skill_height_range(Skill skill) const { return policies_.height_range(skill); }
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
  const StateHistory& history() const { return recorder_.history(); }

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
  using Control = std::variant<Request, PauseRequest, StepRequest, SpeedRequest, ResetRequest, PolicyRequest, Scenario,
                               ForkRequest>;

  // The episode running now: its number (0, 1, ...: the next one after a reset once something
  // was published), how it began, and the sim time it began at, from which scenario time counts.
  class CurrentEpisode {
   public:
    // A new episode began at sim time `time`; counted as a new one when `counted`.
    void begin(uint64_t seed, InitialPose pose, StateId start, double time, bool counted);
    uint64_t number() const { return number_; }
    uint64_t seed() const { return seed_; }
    InitialPose pose() const { return pose_; }
    StateId start() const { return start_; }
    double start_time() const { return start_time_; }
    double scenario_time(double sim_time) const { return sim_time - start_time_; }

   private:
    uint64_t number_ = 0, seed_ = 0;
    InitialPose pose_ = InitialPose::Stand;
    StateId start_ = StateId::StandUp;
    double start_time_ = 0;
  };

  // The policy ticks a step request still has to run, and that request.
  struct PendingSteps {
    int ticks = 0;
    uint64_t request = 0;  // marked applied once its ticks ran
  };

  uint64_t submit(Control request) { return queue_.submit(std::move(request)); }
  void run();                // the sim thread: run_until_stopped, and a new episode after an error
  void run_until_stopped();  // requests, pacing and ticks until stop()
  // Applies queued requests; stops early after a step request (the ticks come first).
  void drain_requests();
  void apply(const Control& control);
  void apply_request(const Request& request);  // through engine/scenario/apply.h
  // What the session does with a request applied (by it or by the scenario's player): logged as
  // an event, the history's latest event and marks, a notice when clamped or refused.
  void on_applied(const Request& request, const Applied& applied);
  void post_notice(double time, std::string text) { notices_.post(time, std::move(text)); }
  void apply_due_scenario_events();
  void start_scenario(const Scenario& scenario);  // a new episode that plays the scenario's events
  void tick_once();
  void replay_fork_tick();  // one tick of a fork's replay, unpaced; goes live at its tick
  void leave_review();      // sim thread: the live pose again
  // Throws std::invalid_argument naming "t" when t lies outside span (or span is empty).
  void check_in_history(std::optional<double> t, const HistorySpan& span) const;
  // After a tick: a divergence starts a new episode (the sim was put back at rest), a new
  // estimator fault or the policy's new skill report becomes the notice. True when the episode
  // was restarted.
  bool report_after_tick();
  void tick_pose_only();  // publishes the pose without stepping (after a reset)
  void publish_status();
  void reset_episode(uint64_t seed, InitialPose pose, StateId start);  // a new episode, no scenario
  void begin_episode(uint64_t seed, InitialPose pose, StateId start);  // after the episode's reset
  double scenario_time() const { return current_.scenario_time(episode_->sim().time()); }
  const std::string& driver_name() const { return estimators_.name(episode_->driver()); }

  std::unique_ptr<Episode> episode_;  // the sim thread's alone once start() ran
  LoadedEstimators estimators_;
  PolicyRoster policies_;
  ModelPtr model_;
  int trunk_body_ = 0;
  double policy_dt_ = 0.002;
  bool randomization_ = true;

  // Sim-thread state (touched only by the sim thread once running).
  Pacing pacing_;
  PendingSteps steps_;
  CurrentEpisode current_;
  std::optional<ScenarioPlayer> player_;  // a loaded scenario's (or a fork's replay's) events
  HistoryRecorder recorder_;
  ForkReplay fork_;

  RequestQueue<Control> queue_;
  PublishedState published_;  // what the other threads read
  Notices notices_;
  TelemetryRing telemetry_;
  EventLog events_;  // this episode so far: its start, its driver and its requests
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace set::session
