// Dataset collection (engine/lab/collect): determinism across thread counts, what the rows hold,
// seeds, falls, bad options and the all-or-nothing output directory; offline scoring; provenance.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include <unistd.h>

#include "tests/estimator/test_normalization.h"
#include "tests/common/csv_file.h"
#include "common/paths.h"
#include "common/random.h"
#include "engine/lab/collect/collector.h"
#include "engine/lab/training/offline_eval.h"
#include "common/provenance.h"
#include "engine/policy/skill_table.h"
#include "engine/robot/tasks.h"
#include "engine/lab/training/train_run.h"
#include "engine/lab/training/training_data.h"
#include "estimator/io/npy.h"
#include "tests/estimator/synthetic_data.h"
#include "tests/lab/train_support.h"
#include "estimator/io/safetensors.h"
#include "estimator/mlp/mlp_inference.h"
#include "estimator/set/set_inference.h"

namespace set {

namespace {

namespace fs = std::filesystem;

CollectSetup default_setup() {
  return load_collect_setup(project_root());
}

CollectOptions tiny_options(int episodes = 3, double seconds = 2.0) {
  CollectOptions o = collect_options(project_root());
  o.episodes = episodes;
  o.seconds = seconds;
  o.seed = 7;
  o.progress = false;
  o.design.hold_seconds = {0.5, 1.0};  // several commands even in a short episode
  o.design.push_probability = 0.5;
  return o;
}

// One episode of task, seconds long, from the dataset seed.
Collection collect_one(const std::string& task, double seconds, uint64_t seed = 7) {
  CollectOptions o = tiny_options(1, seconds);
  o.task = task;
  o.seed = seed;
  return collect(default_setup(), o);
}

fs::path scratch(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("collect_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

std::string file_bytes(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Sees what every estimator sees, and reads the truth at the same instant.
class RecordingEstimator : public Estimator {
 public:
  RecordingEstimator(const Sim& sim, std::vector<Observation>& seen, std::vector<ImuExtension>& imu,
                     std::vector<Privileged>& truth)
      : sim_(sim), seen_(seen), imu_(imu), truth_(truth) {}
  void reset() override {}
  Privileged update(const Observation& o, const ImuExtension& imu) override {
    seen_.push_back(o);
    imu_.push_back(imu);
    truth_.push_back(sim_.truth());
    return {};
  }
  std::string_view name() const override { return "recorder"; }

 private:
  const Sim& sim_;
  std::vector<Observation>& seen_;
  std::vector<ImuExtension>& imu_;
  std::vector<Privileged>& truth_;
};

}  // namespace

TEST(Collect, OneAndTwoThreadsWriteByteIdenticalArrays) {
  const CollectSetup setup = default_setup();
  CollectOptions options = tiny_options(3, 1.5);
  options.imu = true;
  const fs::path one = scratch("threads1"), two = scratch("threads2");
  options.threads = 1;
  {
    DatasetWriter w(one, false);
    w.commit(collect(setup, options));
  }
  options.threads = 2;
  {
    DatasetWriter w(two, false);
    w.commit(collect(setup, options));
  }
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(one)) {
    if (entry.path().extension() != ".npy") continue;
    const fs::path other = two / entry.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_EQ(file_bytes(entry.path()), file_bytes(other)) << entry.path().filename();
    ++compared;
  }
  EXPECT_GE(compared, 9);  // obs, priv, episode_start, time, command, contacts, state, imu, stance_phase
  const Dataset d = load_dataset(one);
  EXPECT_EQ(d.episodes(), 3);
  EXPECT_GT(d.rows(), 3 * 60);
  fs::remove_all(one);
  fs::remove_all(two);
}

TEST(Collect, RowsHoldWhatTheEstimatorsSawAndTheTruth) {
  const CollectSetup setup = default_setup();
  CollectOptions options = tiny_options(1, 2.0);
  options.imu = true;
  std::vector<Observation> seen;
  std::vector<ImuExtension> imu;
  std::vector<Privileged> truth;
  const uint64_t seed = collect_episode_seed("walk", options.seed, 0);
  EpisodeRecording rec = record_episode(setup, options, "walk", seed, [&](Episode& e) {
    e.add_estimator(std::make_unique<RecordingEstimator>(e.sim(), seen, imu, truth));
  });
  ASSERT_EQ(rec.rows, 100);  // 2 s at 50 Hz, no fall
  ASSERT_EQ(static_cast<int64_t>(seen.size()), rec.rows);
  bool any_command = false, any_noise_difference = false;
  for (int64_t r = 0; r < rec.rows; ++r) {
    for (int k = 0; k < kObsDim; ++k)
      ASSERT_EQ(rec.obs[r * kObsDim + k], static_cast<float>(seen[r].values[k])) << "row " << r << " entry " << k;
    const auto t = truth[r].as_array();
    for (int k = 0; k < kPrivDim; ++k) ASSERT_EQ(rec.priv[r * kPrivDim + k], static_cast<float>(t[k])) << "row " << r;
    any_command |= seen[r].cmd(0) != 0 || seen[r].cmd(1) != 0;
    // The observation is noisy: its projected gravity is not the truth's unit vector exactly.
    double g2 = 0;
    for (int i = 0; i < 3; ++i) g2 += seen[r].gravity(i) * seen[r].gravity(i);
    any_noise_difference |= std::abs(g2 - 1.0) > 1e-3;
    // The IMU extension too, as the estimators got it.
    ImuExtension back;
    rec.imu.fill(r, back);
    ASSERT_EQ(back.count, imu[r].count) << "row " << r;
    for (int s = 0; s < back.count; ++s)
      for (int k = 0; k < 3; ++k) {
        ASSERT_FLOAT_EQ(back.gyro[s][k], imu[r].gyro[s][k]);
        ASSERT_FLOAT_EQ(back.accel[s][k], imu[r].accel[s][k]);
      }
    for (int l = 0; l < kNumLegs; ++l) ASSERT_FLOAT_EQ(back.stance_phase[l], imu[r].stance_phase[l]);
  }
  EXPECT_TRUE(any_command);
  EXPECT_TRUE(any_noise_difference);
  EXPECT_EQ(imu[0].count, 0);   // nothing before the first tick
  EXPECT_EQ(imu[1].count, 20);  // 1 kHz physics, 50 Hz estimator
  EXPECT_NEAR(rec.time[1] - rec.time[0], 0.02, 1e-6);
}

TEST(Collect, EpisodeSeedsComeFromTheCollectPurposeAndIndex) {
  const CollectSetup setup = default_setup();
  CollectOptions options = tiny_options(2, 0.2);
  Collection c = collect(setup, options);
  const auto& seeds = c.dataset.meta.at("episode_seeds");
  ASSERT_EQ(seeds.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(seeds[i].get<uint64_t>(), derive_seed("collect-walk", 7, i));
    EXPECT_NE(seeds[i].get<uint64_t>(), derive_seed("eval", 7, i));
  }
  EXPECT_EQ(c.dataset.meta.at("seed_purpose"), "collect-walk");
  EXPECT_NE(collect_episode_seed("all", 7, 0), collect_episode_seed("walk", 7, 0));
  EXPECT_EQ(c.dataset.meta.at("policy_config_hash"), policy_config_hash(setup.engine.root));
  EXPECT_EQ(c.dataset.meta.at("rates").at("estimator_hz"), 50);
  EXPECT_EQ(c.dataset.meta.at("noise").at("qd"), setup.engine.sensors.qd);
}

TEST(Collect, RowsAfterAFallAreCutAndCounted) {
  const CollectSetup setup = default_setup();
  CollectOptions options = tiny_options(1, 6.0);
  options.design.push_probability = 1.0;
  options.design.push_speed = {4.0, 4.0};  // a shove no trot survives
  Collection c = collect(setup, options);
  const auto& counts = c.dataset.meta.at("counts");
  EXPECT_EQ(counts.at("falls"), 1);
  EXPECT_LT(c.dataset.rows(), 300);
  EXPECT_EQ(counts.at("rows_cut_after_fall").get<int64_t>(), 300 - c.dataset.rows());
  EXPECT_TRUE(c.dataset.meta.at("episodes")[0].at("fell").get<bool>());
}

TEST(Collect, KnockdownsTipTheTrotOverAndKeptFallsRunToTheResetTrigger) {
  const CollectSetup setup = default_setup();
  CollectOptions options = tiny_options(1, 12.0);
  options.design.push_probability = 0;
  options.design.hold_seconds = {6.0, 6.0};
  options.design.knockdown_probability = 1.0;
  options.keep_falls = true;
  Collection kept = collect(setup, options);
  const auto& episode = kept.dataset.meta.at("episodes")[0];
  EXPECT_TRUE(episode.at("fell").get<bool>());
  EXPECT_EQ(kept.dataset.meta.at("after_fall"), "kept");
  ASSERT_EQ(episode.at("knockdowns").size(), 1u) << "the first segment's knockdown ends the episode";
  EXPECT_EQ(episode.at("reset_triggers"), 1);
  ASSERT_FALSE(kept.state.empty());
  EXPECT_EQ(kept.state.back(), static_cast<int64_t>(StateId::Recover)) << "the last row is the trigger's";
  EXPECT_EQ(std::count(kept.state.begin(), kept.state.end(), static_cast<int64_t>(StateId::Recover)), 1)
      << "the roll and the stand-up are not recorded";
  const int64_t last = kept.dataset.rows() - 1;
  EXPECT_LT(kept.dataset.priv[last * kPrivDim], setup.policy.stand.h_walk) << "the trigger's trunk is low";
  EXPECT_EQ(kept.dataset.meta.at("counts").at("rows_cut_after_fall").get<int64_t>(), 600 - kept.dataset.rows());

  options.keep_falls = false;  // the same episode, cut at its fall
  Collection cut = collect(setup, options);
  EXPECT_EQ(cut.dataset.meta.at("after_fall"), "cut");
  EXPECT_LT(cut.dataset.rows(), kept.dataset.rows());
  EXPECT_TRUE(std::equal(cut.dataset.obs.begin(), cut.dataset.obs.end(), kept.dataset.obs.begin()));
}

TEST(Collect, TasksWithoutTheirSkillAreRefusedAndAllNamesThem) {
  const SkillAvailable walking_only = [](Skill) { return false; };
  EXPECT_THROW(select_tasks("run", walking_only), std::invalid_argument);
  for (const char* task : {"jump", "backflip", "sideflip"}) {
    try {
      select_tasks(task, walking_only);
      FAIL() << task << " was accepted";
    } catch (const TaskUnavailable& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("the policy has no ") + task + " skill (configs/skills/" + task +
                                           ".json is missing)"),
                std::string::npos)
          << e.what();
    }
  }
  const TaskSelection all = select_tasks("all", walking_only);
  EXPECT_EQ(all.tasks, std::vector<std::string>{"walk"});
  for (const char* missing : {"jump", "backflip", "sideflip"}) EXPECT_NE(all.note.find(missing), std::string::npos);
  EXPECT_TRUE(select_tasks("walk", walking_only).note.empty());

  const SkillAvailable with_jump = [](Skill s) { return s == Skill::Jump; };
  const TaskSelection some = select_tasks("all", with_jump);
  EXPECT_EQ(some.tasks, (std::vector<std::string>{"walk", "jump"}));
  const std::string left_out = some.note.substr(some.note.find("only:"));
  EXPECT_EQ(left_out.find("jump"), std::string::npos) << some.note;
  EXPECT_NE(left_out.find("backflip, sideflip"), std::string::npos) << some.note;
  EXPECT_NE(left_out.find("configs/skills/"), std::string::npos) << some.note;
}

TEST(Collect, AvailabilityFollowsThePolicy) {
  const CollectSetup shipped = default_setup();
  const SkillAvailable skills = policy_skills(shipped.policy);
  const Policy policy(shipped.policy);
  for (Skill s : all_skills()) EXPECT_EQ(skills(s), policy.skill_available(s));
  EXPECT_TRUE(skills(Skill::Backflip)) << "configs/skills/backflip.json ships";
  EXPECT_NO_THROW(select_tasks("backflip", skills));

  // A policy without its flips (whichever configs ship): their tasks are refused, naming the file.
  CollectSetup no_flips = default_setup();
  no_flips.policy.backflip.reset();
  no_flips.policy.sideflip.reset();
  for (const char* task : {"backflip", "sideflip"}) {
    CollectOptions o = tiny_options();
    o.task = task;
    try {
      collect(no_flips, o);
      ADD_FAILURE() << task << " was collected without its skill";
    } catch (const TaskUnavailable& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("configs/skills/") + task + ".json is missing"),
                std::string::npos)
          << e.what();
    }
  }
}

// Skill episodes run forward and request the skill once per segment; the jump signal in o shows it.
// Episodes start as scenarios do: standing up (no command), then walking on the drawn commands;
// --start locomotion walks from the first tick.
TEST(Collect, EpisodesStandUpFirstUnlessAskedToStartWalking) {
  const CollectSetup setup = default_setup();
  CollectOptions o = tiny_options(1, 3.0);
  Collection standing = collect(setup, o);
  const double walks_at = setup.policy.stand.stand_up_time + setup.policy.stand.stand_settle_time;
  ASSERT_GT(walks_at, 0.5);
  ASSERT_EQ(standing.dataset.rows(), 150);
  EXPECT_EQ(standing.state[0], static_cast<int64_t>(StateId::StandUp));
  EXPECT_EQ(standing.dataset.meta.at("start"), "stand_up");
  int64_t first_walk = -1;
  for (int64_t r = 0; r < standing.dataset.rows(); ++r) {
    const float t = standing.time[static_cast<size_t>(r)];
    if (t < walks_at - 0.03) {
      for (int k = 0; k < 3; ++k) ASSERT_EQ(standing.command[4 * r + k], 0.f) << "row " << r << ": no command while standing up";
    }
    if (first_walk < 0 && standing.state[r] == static_cast<int64_t>(StateId::Locomotion)) first_walk = r;
  }
  ASSERT_GE(first_walk, 0) << "the policy walks after the stand-up";
  EXPECT_NEAR(standing.time[static_cast<size_t>(first_walk)], walks_at, 0.05);
  bool commanded = false;
  for (int64_t r = first_walk; r < standing.dataset.rows(); ++r) commanded |= standing.command[4 * r] != 0.f;
  EXPECT_TRUE(commanded);

  o.stand_up = false;
  Collection walking = collect(setup, o);
  EXPECT_EQ(walking.state[0], static_cast<int64_t>(StateId::Locomotion));
  EXPECT_EQ(walking.dataset.meta.at("start"), "locomotion");
}

TEST(Collect, JumpEpisodesRequestTheSkillAndItsSignalReachesTheObservation) {
  ASSERT_TRUE(policy_skills(default_setup().policy)(Skill::Jump)) << "the policy has no running jump";
  const Collection c = collect_one("jump", 8.0);
  EXPECT_GE(c.summary.skill_requests, 2);
  EXPECT_GE(c.summary.skills_accepted, 1);
  int signal_rows = 0, skill_rows = 0;
  for (int64_t r = 0; r < c.dataset.rows(); ++r) {
    signal_rows += c.dataset.obs_row(r)[Observation::kCmd + 4] == 1.f;
    skill_rows += c.state[r] == static_cast<int64_t>(StateId::Skill);
  }
  EXPECT_GT(signal_rows, 0);
  EXPECT_GT(skill_rows, 0);
  EXPECT_EQ(c.dataset.episode_tasks, std::vector<std::string>{"jump"});
  EXPECT_EQ(c.dataset.meta.at("seed_purpose"), "collect-jump");
}

// Flip episodes: the target height comes from the flip's own range, the run is straight, and the
// flip's tilt past 60° is not cut as a fall.
TEST(Collect, FlipEpisodesRunStraightAtTheFlipsHeightsAndAFlipIsNotAFall) {
  const CollectSetup setup = default_setup();
  ASSERT_TRUE(policy_skills(setup.policy)(Skill::Backflip)) << "the policy has no backflip";
  const Collection c = collect_one("backflip", 7.0, 3);
  ASSERT_GE(c.summary.skill_requests, 1);
  EXPECT_EQ(c.summary.skills_accepted, c.summary.skill_requests) << "heights drawn from backflip.json's range";
  const auto range = setup.policy.backflip->height_range;
  int skill_rows = 0, tilted_in_skill = 0;
  for (int64_t r = 0; r < c.dataset.rows(); ++r) {
    EXPECT_EQ(c.command[4 * r + 1], 0.f) << "vy, row " << r;
    EXPECT_EQ(c.command[4 * r + 2], 0.f) << "yaw rate, row " << r;
    EXPECT_GE(c.command[4 * r + 3], range[0] - 1e-6);
    EXPECT_LE(c.command[4 * r + 3], range[1] + 1e-6);
    const bool in_skill = c.state[r] == static_cast<int64_t>(StateId::Skill);
    skill_rows += in_skill;
    tilted_in_skill += in_skill && c.dataset.obs_row(r)[Observation::kGravity + 2] > -0.5f;  // past 60°
  }
  EXPECT_GT(tilted_in_skill, 0) << "the rows go on through the flip's upside-down part";
  EXPECT_GT(skill_rows, 25);
  EXPECT_EQ(c.dataset.meta.at("skill_segments").at("flips").at("vy"), 0);
}

TEST(Collect, BadOptionsAreClearErrors) {
  CollectOptions o = tiny_options();
  o.episodes = 0;
  try {
    validate_collect_options(o, [](Skill) { return false; });
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("episodes"), std::string::npos);
  }
  o = tiny_options();
  o.task = "trot";
  try {
    validate_collect_options(o, [](Skill) { return false; });
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown task 'trot'"), std::string::npos);
  }
  o = tiny_options();
  o.design.knockdown_probability = 0.5;
  o.design.knockdown_force = {300, 350};
  o.design.knockdown_duration = 0.2;  // 70 N·s: more than any push may carry
  try {
    validate_collect_options(o, [](Skill) { return false; });
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("knockdowns: force: force × duration"), std::string::npos);
  }
}

TEST(DatasetWriter, UnwritableOutFailsAtOnceAndLeavesNothing) {
  const fs::path file = scratch("plain-file");
  std::ofstream(file) << "not a directory";
  const fs::path out = file / "dataset";  // a path under a regular file
  try {
    DatasetWriter w(out, false);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(out.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  fs::remove(file);
}

TEST(DatasetWriter, NothingAppearsUntilCommitAndAnExistingDatasetIsKept) {
  const fs::path out = scratch("atomic");
  fs::path tmp = out;
  tmp += ".tmp";
  {
    DatasetWriter w(out, false);
    EXPECT_TRUE(fs::exists(tmp));
    EXPECT_FALSE(fs::exists(out));
  }  // abandoned, as when collection throws
  EXPECT_FALSE(fs::exists(tmp));
  EXPECT_FALSE(fs::exists(out));

  const CollectSetup setup = default_setup();
  {
    DatasetWriter w(out, false);
    w.commit(collect(setup, tiny_options(1, 0.2)));
  }
  EXPECT_TRUE(fs::exists(out / "meta.json"));
  EXPECT_FALSE(fs::exists(tmp));
  EXPECT_THROW(DatasetWriter(out, false), std::runtime_error);
  EXPECT_TRUE(fs::exists(out / "obs.npy"));
  {
    DatasetWriter w(out, true);
    w.commit(collect(setup, tiny_options(2, 0.2)));
  }
  EXPECT_EQ(load_dataset(out).episodes(), 2);
  fs::remove_all(out);
}

// ---- offline scoring ----

namespace {

Dataset synthetic_dataset(int episodes, int rows_per_episode) {
  Dataset d;
  Rng rng(3);
  for (int e = 0; e < episodes; ++e) {
    d.episode_start.push_back(d.rows());
    d.episode_tasks.push_back("walk");
    for (int r = 0; r < rows_per_episode; ++r) {
      for (int k = 0; k < kObsDim; ++k) d.obs.push_back(static_cast<float>(rng.symmetric(1.0)));
      d.priv.push_back(static_cast<float>(0.25 + 0.01 * rng.symmetric(1.0)));
      for (int k = 0; k < 3; ++k) d.priv.push_back(static_cast<float>(rng.symmetric(0.5)));
    }
  }
  return d;
}

class ConstantEstimator : public Estimator {
 public:
  void reset() override { ++resets; }
  Privileged update(const Observation&, const ImuExtension&) override { return {0.25, 0, 0, 0}; }
  std::string_view name() const override { return "constant"; }
  int resets = 0;
};

using test::unit_normalization;

}  // namespace

TEST(OfflineRmse, MatchesAHandComputedRmseAndResetsAtEachEpisode) {
  const Dataset d = synthetic_dataset(3, 40);
  ConstantEstimator constant;
  const TargetRmse r = offline_rmse(constant, d, {0, 2}, FeedbackMode::Autoregressive);
  EXPECT_EQ(constant.resets, 2);
  EXPECT_EQ(r.rows, 80);
  std::array<double, 4> sq{};
  for (int e : {0, 2})
    for (int64_t row = d.episode_begin(e); row < d.episode_end(e); ++row) {
      const float* p = d.priv_row(row);
      const double est[4] = {0.25, 0, 0, 0};
      for (int k = 0; k < 4; ++k) sq[k] += (p[k] - est[k]) * (p[k] - est[k]);
    }
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(r.rmse[k], std::sqrt(sq[k] / 80), 1e-9);
}

TEST(OfflineRmse, TeacherForcingChangesSetButNotTheMlp) {
  const Dataset d = synthetic_dataset(2, 30);
  SetConfig c;
  c.d_model = 16;
  c.heads = 2;
  c.blocks = 2;
  c.context = 4;
  SetEstimator set_estimator({c, unit_normalization(), init_set_params(c, 5)});
  const TargetRmse tf = offline_rmse(set_estimator, d, {0, 1}, FeedbackMode::TeacherForced);
  const TargetRmse ar = offline_rmse(set_estimator, d, {0, 1}, FeedbackMode::Autoregressive);
  double difference = 0;
  for (int k = 0; k < 4; ++k) difference += std::abs(tf.rmse[k] - ar.rmse[k]);
  EXPECT_GT(difference, 1e-6);
  // The same mode twice gives the same numbers: the estimator is reset per episode.
  const TargetRmse ar2 = offline_rmse(set_estimator, d, {0, 1}, FeedbackMode::Autoregressive);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(ar.rmse[k], ar2.rmse[k]);

  MlpConfig m;
  m.history = 3;
  m.width = 16;
  MlpEstimator mlp({m, unit_normalization(), init_mlp_params(m, 5)});
  const TargetRmse mtf = offline_rmse(mlp, d, {0, 1}, FeedbackMode::TeacherForced);
  const TargetRmse mar = offline_rmse(mlp, d, {0, 1}, FeedbackMode::Autoregressive);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(mtf.rmse[k], mar.rmse[k]);
}

// ---- training data and provenance ----

TEST(TrainingData, ConcatenatesDatasetsInOrderWithTheirHashes) {
  const fs::path a = scratch("data-a"), b = scratch("data-b");
  Dataset da = synthetic_dataset(2, 10), db = synthetic_dataset(3, 7);
  da.meta = {{"policy_config_hash", "fnv1a64:1"}, {"task", "walk"}};
  db.meta = {{"policy_config_hash", "fnv1a64:1"}, {"task", "walk"}};
  save_dataset(a, da);
  save_dataset(b, db);
  TrainingData t = load_training_data({a, b});
  EXPECT_EQ(t.dataset.rows(), 20 + 21);
  EXPECT_EQ(t.dataset.episodes(), 5);
  EXPECT_EQ(t.dataset.episode_start, (std::vector<int64_t>{0, 10, 20, 27, 34}));
  EXPECT_EQ(t.dataset.obs_row(20)[5], db.obs_row(0)[5]);
  EXPECT_EQ(t.policy_config_hash(), "fnv1a64:1");
  ASSERT_EQ(t.sources.size(), 2u);
  EXPECT_EQ(t.sources[0].hash, dataset_hash(a));
  EXPECT_NE(t.sources[0].hash, t.sources[1].hash);

  db.meta["policy_config_hash"] = "fnv1a64:2";
  save_dataset(b, db);
  EXPECT_EQ(load_training_data({a, b}).policy_config_hash(), "mixed");
  EXPECT_THROW(load_training_data({a, scratch("missing")}), FormatError);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Provenance, PolicyConfigHashFollowsThePolicyAndRobotFiles) {
  const fs::path root = scratch("root");
  fs::create_directories(root / "configs" / "policy");
  const fs::path real = project_root();
  for (const auto& f : policy_config_files(real)) {
    fs::create_directories((root / f).parent_path());
    fs::copy_file(real / f, root / f, fs::copy_options::overwrite_existing);
  }
  EXPECT_EQ(policy_config_hash(root), policy_config_hash(real));
  // A value changed (the first number of the file, + 0.01) changes the hash; white space does not.
  auto retune = [](const fs::path& file) {
    nlohmann::json j = nlohmann::json::parse(std::ifstream(file));
    for (auto& [key, value] : j.items())
      if (value.is_number()) {
        value = value.get<double>() + 0.01;
        break;
      }
    std::ofstream(file) << j.dump(2);
  };
  std::ofstream(root / "configs" / "policy" / "locomotion.json", std::ios::app) << " ";
  EXPECT_EQ(policy_config_hash(root), policy_config_hash(real));
  retune(root / "configs" / "policy" / "locomotion.json");
  const std::string retuned = policy_config_hash(root);
  EXPECT_NE(retuned, policy_config_hash(real));
  retune(root / "configs" / "robot.json");
  EXPECT_NE(policy_config_hash(root), retuned);
  // A skill config has its own hash, outside the walking policy's.
  const std::string walking = policy_config_hash(root);
  fs::create_directories(root / "configs" / "skills");
  std::ofstream(root / "configs" / "skills" / "recover.json") << "{}";
  EXPECT_EQ(policy_config_hash(root), walking);
  const nlohmann::json hashes = config_file_hashes(root);
  EXPECT_TRUE(hashes.contains("configs/skills/recover.json"));
  EXPECT_TRUE(hashes.contains("configs/policy/locomotion.json"));
  EXPECT_EQ(policy_config_hash(root).rfind("fnv1a64:", 0), 0u);
  fs::remove_all(root);
}

// ---- a smoke training run (tiny model, a few steps): what the weight file and its neighbours hold ----

TEST(TrainRun, WritesScoredWeightsWithProvenanceAndALossCurve) {
  const fs::path dir = scratch("train-data"), out = scratch("model.safetensors");
  Dataset d = synthetic_dataset(10, 30);
  d.meta = {{"policy_config_hash", "fnv1a64:feedfeedfeedfeed"}, {"task", "walk"}};
  save_dataset(dir, d);
  for (const std::string model : {"set", "mlp"}) {
    TrainRunOptions o = test::tiny_train_run(model, dir, out, 3);
    o.config.warmup_steps = 1;
    std::vector<std::string> warnings;
    o.warn = [&](const std::string& w) { warnings.push_back(w); };
    const TrainRunResult r = run_training(o);

    ASSERT_TRUE(fs::exists(out)) << model;
    fs::path partial = out;
    partial += ".partial";
    EXPECT_FALSE(fs::exists(partial));
    ASSERT_EQ(warnings.size(), 1u);  // the data's policy config is not the current one
    EXPECT_NE(warnings[0].find("fnv1a64:feedfeedfeedfeed"), std::string::npos);

    const TensorFile weights = read_safetensors(out);
    EXPECT_EQ(weights.meta("estimator"), model);
    EXPECT_EQ(weights.meta("policy_config_hash"), "fnv1a64:feedfeedfeedfeed");
    EXPECT_EQ(weights.meta("policy_config_hash_at_training"), policy_config_hash(project_root()));
    const auto data = nlohmann::json::parse(weights.meta("data"));
    ASSERT_EQ(data.size(), 1u);
    EXPECT_EQ(data[0].at("hash"), dataset_hash(dir));
    EXPECT_EQ(data[0].at("rows"), 300);
    const auto test = nlohmann::json::parse(weights.meta("test_rmse"));
    ASSERT_TRUE(r.has_test);
    EXPECT_EQ(test.at("autoregressive").at("rows").get<int64_t>(), r.test_autoregressive.rows);
    EXPECT_EQ(r.test_autoregressive.rows, 30 * static_cast<int64_t>(r.train.split.test.size()));
    EXPECT_GT(r.test_teacher_forced.rmse[1], 0.0);
    if (model == "mlp") {
      for (int k = 0; k < 4; ++k) EXPECT_EQ(r.test_teacher_forced.rmse[k], r.test_autoregressive.rmse[k]);
    }

    const test::CsvFile curve = test::read_csv_file(loss_curve_path(out));
    EXPECT_EQ(curve.header, "step,train_loss,val_loss,best_val_loss,learning_rate,grad_norm,seconds");
    EXPECT_EQ(curve.rows, 3);
  }
  fs::remove_all(dir);
  fs::remove(out);
  fs::remove(loss_curve_path(out));
}

}  // namespace set
