#pragma once
// Dataset collection (issue 5, item 1): the policy rolled out with `truth` driving (the paper's
// stage-2 data) through randomized commands held 2–5 s across the command ranges, occasional
// pushes, sensor noise and domain randomization from the configs; in skill episodes (jump, ...)
// running commands with one skill request per segment. One row per estimator tick.
//
// Each episode is built and run from its own seed, derive_seed("collect-<task>", seed, index),
// on a fresh Episode, and the episodes are concatenated in index order: the dataset does not
// depend on the thread count. Rows after a fall (has_fallen) are cut, and counted.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/lab/collect/offline_eval.h"
#include "engine/robot/tasks.h"
#include "engine/robot/episode.h"
#include "estimator/dataset.h"

namespace set {

struct CollectOptions {
  std::string task = "walk";      // walk | jump | backflip | sideflip | all
  int episodes = 1;
  uint64_t seed = 1;
  double seconds = 20.0;          // per episode, unless it falls
  int threads = 2;
  bool progress = true;           // a bar on stderr
  std::string driver = "truth";   // the estimator driving the policy (truth: the paper's stage-2 data)
  // Each episode starts as every scenario and the dashboard do: standing up from the stand pose
  // (stand_up, then stand: configs/policy/stand.json), its first command segment once the policy
  // walks. false: in locomotion from the first tick, as every dataset before session 6 did, whose
  // estimators never saw a stand-up and erred most there.
  bool stand_up = true;
  double zero_command_probability = 0.1;  // per command segment: stand still
  std::array<double, 2> hold_seconds{2.0, 5.0};
  double push_probability = 0.15;          // per command segment (walk episodes)
  std::array<double, 2> push_speed{0.2, 0.6};  // m/s of whole-robot velocity change, horizontal, over 0.1 s
  // Skill episodes (jump, ...): each segment runs forward at a speed from this range, with a small
  // lateral and yaw command, and requests the skill once, at a target height drawn from the
  // skill's height range, at least skill_request_after s into the segment. No pushes.
  std::array<double, 2> skill_run_speed{0.5, 1.5};
  double skill_request_after = 1.0;
  double skill_segment_min = 2.5;          // s: skill segments last at least this long
  // Flip segments run straight (no lateral or yaw command: a backflip with them fell in 5 of 12
  // trials, none without) and leave the robot time to settle after the previous flip's landing
  // (a second flip 0.7 s after a landing failed in 12 of 12).
  double flip_request_after = 2.5;
  double flip_segment_min = 4.5;
};

// One episode's rows and what happened in it.
struct EpisodeRecording {
  std::string task;
  uint64_t seed = 0;
  int64_t rows = 0;
  std::vector<float> obs;       // rows x 47: o as the estimators saw it (noisy, cmd filled)
  std::vector<float> priv;      // rows x 4: truth o'
  std::vector<float> estimate;  // rows x 4: the driver's ô'
  std::vector<float> time;      // rows: s since the episode start
  std::vector<float> command;   // rows x 4: vx, vy, yaw rate, jump height
  std::vector<float> contacts;  // rows x 4: true foot contacts (FR, FL, RR, RL), 0 or 1
  std::vector<int64_t> state;   // rows: StateId of the policy's FSM
  ImuRows imu;                  // the IMU extension the estimators saw (samples, stance phase)
  int64_t planned_rows = 0;     // estimator ticks in `seconds`
  bool fell = false;
  double fell_at = -1;          // s
  bool diverged = false;        // the simulation blew up (also counted as a fall)
  int reset_triggers = 0, false_resets = 0;
  nlohmann::json pushes = nlohmann::json::array();  // [{time, dv}]
  nlohmann::json skills = nlohmann::json::array();  // [{time, height, accepted, reason}]
  int skill_requests = 0, skills_accepted = 0;
  // Stride-averaged velocity tracking (true v against the command), counted from 1 s after each
  // command change: sums of squares of (vx, vy, yaw rate) errors and their count.
  std::array<double, 3> tracking_sq{};
  long tracking_count = 0;
  // The driver's estimate against the truth: sums of squared errors (h, vx, vy, vz).
  std::array<double, 4> estimate_sq{};

  int64_t rows_cut() const { return planned_rows - rows; }
};

struct CollectSetup {
  EngineConfig engine;
  PolicyConfig policy;
  std::filesystem::path root;  // for the estimator factory (weights of a learned driver)
};

// Called once per episode after the estimators are added and before the reset: tests add
// shadow estimators here to see what the estimators see.
using EpisodeHook = std::function<void(Episode&)>;

uint64_t collect_episode_seed(const std::string& task_flag, uint64_t seed, int index);

EpisodeRecording record_episode(const CollectSetup& setup, const CollectOptions& options, const std::string& task,
                                uint64_t episode_seed, const EpisodeHook& hook = nullptr);

struct CollectSummary {
  int episodes = 0, falls = 0, diverged = 0, empty_dropped = 0, pushes = 0;
  int skill_requests = 0, skills_accepted = 0;
  int reset_triggers = 0, false_resets = 0;
  int64_t rows = 0, rows_cut = 0;
  std::array<double, 3> tracking_rmse{};  // vx, vy, yaw rate
  std::array<double, 4> estimate_rmse{};  // the driver's, per target (0 for truth)
  double seconds = 0;                     // wall-clock
};

struct Collection {
  Dataset dataset;                 // obs, priv, episode_start, tasks, meta
  std::vector<float> estimate, time, command, contacts;
  std::vector<int64_t> state;
  ImuRows imu;
  CollectSummary summary;
};

// Which skills the policy built from config has (Policy::skill_available).
SkillAvailable policy_skills(const PolicyConfig& config);

// Validates the options (throws std::invalid_argument / TaskUnavailable with a clear message).
void validate_collect_options(const CollectOptions& options, const SkillAvailable& available);
// Runs every episode and concatenates them; `note` receives what "all" leaves out.
Collection collect(const CollectSetup& setup, const CollectOptions& options, const EpisodeHook& hook = nullptr,
                   std::string* note = nullptr);

// Writes out/ as DESIGN.md's dataset plus the extra arrays (time, command, state, contacts, imu,
// stance_phase, and estimate when a learned estimator drove). Everything goes to "<out>.tmp" first and is renamed
// on success. An existing out is an error unless replace is set.
class DatasetWriter {
 public:
  // Checks that out can be written (creates "<out>.tmp" now, so a bad path fails before any work).
  DatasetWriter(const std::filesystem::path& out, bool replace);
  ~DatasetWriter();  // removes "<out>.tmp" unless committed
  void commit(const Collection& collection);
  const std::filesystem::path& tmp() const { return tmp_; }

 private:
  std::filesystem::path out_, tmp_;
  bool replace_, committed_ = false;
};

}  // namespace set
