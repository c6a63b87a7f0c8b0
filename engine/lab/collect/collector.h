#pragma once
// Dataset collection (`collect`): the policy rolled out with `truth` driving (the paper's
// stage-2 data) through randomized command segments across the command ranges, occasional
// pushes (configs/collect.json), sensor noise and domain randomization from the configs; in skill
// episodes (jump, ...) running commands with one skill request per segment. One row per
// estimator tick.
//
// Each episode is built and run from its own seed, derive_seed("collect-<task>", seed, index),
// on a fresh Episode, and the episodes are concatenated in index order: the dataset does not
// depend on the thread count. Rows after a fall (has_fallen) are cut, and counted; with
// keep_falls, the rows up to the reset policy's trigger are kept.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/shard.h"
#include "engine/lab/collect/collect_config.h"
#include "engine/lab/training/offline_eval.h"
#include "engine/robot/episode.h"
#include "engine/robot/tasks.h"
#include "estimator/dataset.h"

namespace set {

struct CollectOptions {
  std::string task = "walk";      // a task of collect_tasks() (walk, then one per skill) or all
  int episodes = 1;
  uint64_t seed = 1;
  double seconds = 0;             // per episode, unless it falls (--seconds; configs/collect.json's default)
  int threads = 2;
  bool progress = true;           // a bar on stderr
  std::string driver = "truth";   // the estimator driving the policy (truth: the paper's stage-2 data)
  // Each episode starts as every scenario and the dashboard do: standing up from the stand pose
  // (stand_up, then stand: configs/policy/stand.json), its first command segment once the policy
  // walks. false: in locomotion from the first tick (the shipped weights' s1 and s2 datasets: their
  // estimators never saw a stand-up). collect_options() sets it from configs/collect.json; --start.
  bool stand_up = true;
  CollectConfig design;  // the segments, pushes and skill segments (configs/collect.json)
  // --shard I/N: record_episodes records only episodes i with i mod N = I (each with its seed).
  Shard shard;
  // --imu: keep the IMU extension the estimators saw (imu.npy and stance_phase.npy, for the Kalman
  // filter's offline scoring and tuning); false leaves it out, two thirds of a dataset's bytes.
  bool imu = false;
  // --keep-falls: rows after a fall go on while the trunk tilts and falls, up to and with the
  // row of the reset policy's trigger, where the episode ends (its roll and stand-up are not
  // recorded); false cuts them at the fall.
  bool keep_falls = false;
};

// The options of configs/collect.json under root: its design, and its defaults for seconds and
// the start; the rest as declared above.
CollectOptions collect_options(const std::filesystem::path& root);

// One episode's rows and what happened in it.
struct EpisodeRecording {
  int index = 0;  // in the collection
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
  ImuRows imu;                  // the IMU extension the estimators saw (samples, stance phase); rows only with --imu
  int64_t planned_rows = 0;     // estimator ticks in `seconds`
  bool fell = false;
  double fell_at = -1;          // s
  bool diverged = false;        // the simulation blew up (also counted as a fall)
  bool estimator_fault = false;  // the driver's estimate went non-finite (also counted as a fall)
  int reset_triggers = 0, false_resets = 0;
  nlohmann::json pushes = nlohmann::json::array();  // [{time, dv}]
  nlohmann::json knockdowns = nlohmann::json::array();  // [{time, force, frame, accepted}]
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
  std::string policy_name = "model";  // meta.json "policy": the model-based FSM or a learned policy
};
// The shipped configs under root (noise and randomization on, as collect uses them).
CollectSetup load_collect_setup(const std::filesystem::path& root);

// Called once per episode after the estimators are added and before the reset: tests add
// shadow estimators here to see what the estimators see.
using EpisodeHook = std::function<void(Episode&)>;

uint64_t collect_episode_seed(const std::string& task_flag, uint64_t seed, int index);

EpisodeRecording record_episode(const CollectSetup& setup, const CollectOptions& options, const std::string& task,
                                uint64_t episode_seed, const EpisodeHook& hook = nullptr);

struct CollectSummary {
  int episodes = 0, falls = 0, diverged = 0, estimator_faults = 0, empty_dropped = 0, pushes = 0, knockdowns = 0;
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
// The two halves of collect: the episodes of options.shard, recorded in index order; and the
// collection made from every episode's recording, in index order.
std::vector<EpisodeRecording> record_episodes(const CollectSetup& setup, const CollectOptions& options,
                                              const EpisodeHook& hook = nullptr, std::string* note = nullptr);
Collection assemble_collection(const CollectSetup& setup, const CollectOptions& options,
                               const std::vector<EpisodeRecording>& recordings);
// The same collection's episode index (episode_start, tasks), meta and summary, its rows left out:
// what a merge needs beside rows it copies from the parts (recordings may hold no rows).
Collection collection_index(const CollectSetup& setup, const CollectOptions& options,
                            const std::vector<EpisodeRecording>& recordings);

// The extra arrays of a dataset as written: contacts (rows x 4) and state (rows) as uint8.
std::vector<uint8_t> contacts_bytes(const std::vector<float>& contacts);
std::vector<uint8_t> state_bytes(const std::vector<int64_t>& state);

// Writes out/ as a dataset (docs/formats.md) plus the extra arrays (time, command, state and contacts as
// uint8, imu and stance_phase when recorded, and estimate when a learned estimator drove). Everything
// goes to "<out>.tmp" first and is renamed on success. An existing out is an error unless replace is set.
class DatasetWriter {
 public:
  // Checks that out can be written (creates "<out>.tmp" now, so a bad path fails before any work).
  DatasetWriter(const std::filesystem::path& out, bool replace);
  ~DatasetWriter();  // removes "<out>.tmp" unless committed
  void commit(const Collection& collection);
  // The same for a collection whose rows come from elsewhere: write_arrays writes every .npy file
  // into tmp(), then meta.json of the index (collection_index's) is written and out renamed.
  void commit_streamed(const Collection& index,
                       const std::function<void(const std::filesystem::path& tmp)>& write_arrays);
  const std::filesystem::path& tmp() const { return tmp_; }

 private:
  std::filesystem::path out_, tmp_;
  bool replace_, committed_ = false;
};

}  // namespace set
