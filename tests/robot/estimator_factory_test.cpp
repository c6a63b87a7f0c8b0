// The estimator factory: names and variants, weight files, fallbacks, clear errors, Episode wiring,
// and the shipped walking weights driving the robot in the loop.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <unistd.h>

#include "tests/estimator/test_normalization.h"
#include "common/paths.h"
#include "engine/lab/collect/collector.h"
#include "engine/lab/training/offline_eval.h"
#include "common/provenance.h"
#include "engine/robot/episode.h"
#include "engine/robot/estimator_factory.h"
#include "engine/lab/evaluation/trials.h"
#include "estimator/io/safetensors.h"
#include "estimator/mlp/mlp_model.h"
#include "estimator/set/set_model.h"

namespace set {

namespace {

namespace fs = std::filesystem;

using test::unit_normalization;

SetModelFile small_set() {
  SetConfig c;
  c.d_model = 16;
  c.heads = 2;
  c.blocks = 1;
  c.context = 4;
  return {c, unit_normalization(), init_set_params(c, 1)};
}

// A project root in a temporary folder: the KF config copied, weights written by the test.
class FactoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("factory_test_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "assets" / "weights");
    fs::create_directories(root_ / "configs" / "estimators");
    fs::copy_file(project_root() / "configs" / "estimators" / "kf.json", root_ / "configs" / "estimators" / "kf.json");
    for (const auto& f : policy_config_files(project_root())) {  // for the policy config hash
      fs::create_directories((root_ / f).parent_path());
      fs::copy_file(project_root() / f, root_ / f);
    }
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path weights(const std::string& file) const { return root_ / "assets" / "weights" / file; }
  fs::path root_;
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const EstimatorError& e) {
    return e.what();
  }
  return "(no EstimatorError)";
}

}  // namespace

TEST(EstimatorName, BareLearnedNamesMeanTheirAllVariant) {
  EstimatorName n = parse_estimator_name("set");
  EXPECT_EQ(n.kind, "set");
  EXPECT_EQ(n.task, "all");
  EXPECT_TRUE(n.bare);
  n = parse_estimator_name("set-tf:walk");
  EXPECT_EQ(n.kind, "set-tf");
  EXPECT_EQ(n.task, "walk");
  EXPECT_FALSE(n.bare);
  EXPECT_EQ(n.text(), "set-tf:walk");
  EXPECT_EQ(parse_estimator_name("mlp:all").text(), "mlp:all");
  EXPECT_EQ(parse_estimator_name("kf").task, "");
  EXPECT_TRUE(is_builtin_estimator("truth"));
  EXPECT_TRUE(is_builtin_estimator("none"));
  EXPECT_FALSE(is_builtin_estimator("kf"));
}

TEST(EstimatorName, UnknownKindsTasksAndVariantsOfUnlearnedOnesAreErrors) {
  EXPECT_NE(error_of([] { parse_estimator_name("gru"); }).find("unknown estimator 'gru'"), std::string::npos);
  EXPECT_NE(error_of([] { parse_estimator_name("set:run"); }).find("unknown task 'run'"), std::string::npos);
  EXPECT_NE(error_of([] { parse_estimator_name("kf:walk"); }).find("no weight variants"), std::string::npos);
  EXPECT_NE(error_of([] { parse_estimator_name("truth:all"); }).find("no weight variants"), std::string::npos);
}

TEST_F(FactoryTest, WeightFilesAreNamedKindDashTask) {
  EXPECT_EQ(weight_file(root_, "set-tf", "walk"), root_ / "assets/weights/set-tf-walk.safetensors");
  EXPECT_EQ(available_estimators(root_), (std::vector<std::string>{"truth", "none", "kf"}));
  save_set_model(weights("set-walk.safetensors"), small_set());
  save_set_model(weights("set-tf-jump.safetensors"), small_set());
  EXPECT_EQ(available_estimators(root_), (std::vector<std::string>{"truth", "none", "kf", "set:walk", "set-tf:jump"}));
}

// A learned policy's own estimator is named by the policy: set:rl-walk is set-rl-walk.safetensors.
TEST_F(FactoryTest, ALearnedPolicysEstimatorIsNamedByThePolicy) {
  EXPECT_EQ(parse_estimator_name("set:rl-walk").task, "rl-walk");
  EXPECT_NE(error_of([] { parse_estimator_name("set:rl-run"); }).find("learned policies: rl-walk"), std::string::npos);
  save_set_model(weights("set-rl-walk.safetensors"), small_set());
  EXPECT_EQ(available_estimators(root_), (std::vector<std::string>{"truth", "none", "kf", "set:rl-walk"}));
  EXPECT_EQ(make_estimator("set:rl-walk", root_).file, weights("set-rl-walk.safetensors"));
}

// The ablations are named like tasks: set:walk-h1 is set-walk-h1.safetensors, listed and made.
TEST_F(FactoryTest, AblationVariantsAreNamedLikeTasksAndListedWhereTheirFilesAre) {
  EXPECT_EQ(parse_estimator_name("set:walk-h1").task, "walk-h1");
  EXPECT_NE(error_of([] { parse_estimator_name("set:walk-h2"); }).find("ablations: walk-1e4, walk-h1, jump-nocmd"),
            std::string::npos);
  save_set_model(weights("set-jump-nocmd.safetensors"), small_set());
  EXPECT_EQ(available_estimators(root_), (std::vector<std::string>{"truth", "none", "kf", "set:jump-nocmd"}));
  MadeEstimator made = make_estimator("set:jump-nocmd", root_);
  EXPECT_EQ(made.name, "set:jump-nocmd");
  EXPECT_EQ(made.file, weights("set-jump-nocmd.safetensors"));
}

TEST_F(FactoryTest, BareSetFallsBackToTheBestVariantWithANote) {
  save_set_model(weights("set-jump.safetensors"), small_set());
  save_set_model(weights("set-walk.safetensors"), small_set());
  MadeEstimator made = make_estimator("set", root_);
  EXPECT_EQ(made.name, "set:walk");  // walk comes before jump
  EXPECT_EQ(made.estimator->name(), "set:walk");
  EXPECT_EQ(made.file, weights("set-walk.safetensors"));
  ASSERT_FALSE(made.notes.empty());
  EXPECT_NE(made.notes[0].find("set-all.safetensors not found; using set:walk"), std::string::npos) << made.notes[0];

  save_set_model(weights("set-all.safetensors"), small_set());
  made = make_estimator("set", root_);
  EXPECT_EQ(made.name, "set:all");
}

TEST_F(FactoryTest, AMissingVariantNamesItsFileAndWhatIsAvailable) {
  save_set_model(weights("set-walk.safetensors"), small_set());
  const std::string e = error_of([&] { make_estimator("set:all", root_); });
  EXPECT_NE(e.find("assets/weights/set-all.safetensors not found"), std::string::npos) << e;
  EXPECT_NE(e.find("available: truth, none, kf, set:walk"), std::string::npos) << e;
  const std::string none = error_of([&] { make_estimator("mlp", root_); });  // no variant at all
  EXPECT_NE(none.find("assets/weights/mlp-all.safetensors not found"), std::string::npos) << none;
}

TEST_F(FactoryTest, ABadWeightFileIsAnErrorNamingIt) {
  std::ofstream(weights("set-walk.safetensors"), std::ios::binary) << "this is not a safetensors file";
  std::string e = error_of([&] { make_estimator("set:walk", root_); });
  EXPECT_NE(e.find("set-walk.safetensors"), std::string::npos) << e;
  // A SET file where an MLP is expected.
  save_set_model(weights("mlp-walk.safetensors"), small_set());
  e = error_of([&] { make_estimator("mlp:walk", root_); });
  EXPECT_NE(e.find("mlp-walk.safetensors"), std::string::npos) << e;
  // A truncated one.
  save_set_model(weights("set-all.safetensors"), small_set());
  fs::resize_file(weights("set-all.safetensors"), fs::file_size(weights("set-all.safetensors")) / 2);
  e = error_of([&] { make_estimator("set:all", root_); });
  EXPECT_NE(e.find("set-all.safetensors"), std::string::npos) << e;
}

TEST_F(FactoryTest, WeightsFromAnotherPolicyConfigGetANote) {
  save_set_model(weights("set-walk.safetensors"), small_set());
  MadeEstimator made = make_estimator("set:walk", root_);
  ASSERT_EQ(made.notes.size(), 1u);
  EXPECT_NE(made.notes[0].find("records no policy config hash"), std::string::npos) << made.notes[0];

  TensorFile t = read_safetensors(weights("set-walk.safetensors"));
  t.metadata["policy_config_hash"] = "fnv1a64:0000000000000000";
  write_safetensors(weights("set-walk.safetensors"), t);
  made = make_estimator("set:walk", root_);
  ASSERT_EQ(made.notes.size(), 1u);
  EXPECT_NE(made.notes[0].find("was trained on data from policy config fnv1a64:0000000000000000"), std::string::npos);
}

TEST_F(FactoryTest, KfNeedsNoWeightsAndMlpLoads) {
  MadeEstimator kf = make_estimator("kf", root_);
  EXPECT_EQ(kf.estimator->name(), "kf");
  EXPECT_TRUE(kf.file.empty());
  MlpConfig m;
  m.history = 2;
  m.width = 8;
  save_mlp_model(weights("mlp-all.safetensors"), {m, unit_normalization(), init_mlp_params(m, 1)});
  EXPECT_EQ(make_estimator("mlp", root_).estimator->name(), "mlp:all");
  EXPECT_THROW(make_estimator("truth", root_), EstimatorError);
}

TEST_F(FactoryTest, AddEstimatorsWiresBuiltinsAndLearnedOnesInOrder) {
  save_set_model(weights("set-walk.safetensors"), small_set());
  EngineConfig engine = load_engine_config(project_root());
  Episode episode(engine, policy_config_for(engine));
  std::vector<std::string> notes;
  add_estimators(episode, {"truth", "set:walk", "kf", "none"}, root_, &notes);
  ASSERT_EQ(episode.estimators().size(), 4u);
  EXPECT_EQ(episode.estimators()[0]->name(), "truth");
  EXPECT_EQ(episode.estimators()[1]->name(), "set:walk");
  EXPECT_EQ(episode.estimators()[2]->name(), "kf");
  EXPECT_EQ(episode.estimators()[3]->name(), "none");
  EXPECT_EQ(notes.size(), 1u);  // the small model records no policy hash

  // A list with a bad name adds nothing.
  Episode other(engine, policy_config_for(engine));
  EXPECT_THROW(add_estimators(other, {"truth", "set:all"}, root_), EstimatorError);
  EXPECT_TRUE(other.estimators().empty());

  // Every estimator runs each tick; the truth drives.
  episode.set_driver(0);
  episode.reset(11);
  int rows = 0;
  while (rows < 10)
    if (episode.tick()) ++rows;
  const TelemetryRow& r = episode.last_row();
  ASSERT_EQ(r.estimates.size(), 4u);
  EXPECT_EQ(r.estimates[0].h, r.truth.h);
  EXPECT_GT(r.estimates[2].h, 0.1);  // the KF is near walking height
  EXPECT_EQ(r.estimates[3].h, episode.policy().config().stand.h_walk);
}

// ---- the shipped walking weights (assets/weights/*-walk.safetensors), on episodes no dataset holds ----

namespace {

CollectSetup shipped_setup() {
  return load_collect_setup(project_root());
}

}  // namespace

// Shadow: truth drives; each estimator runs on the recorded episode. set:walk and mlp:walk feed
// back their own outputs (as in the loop); set-tf, the paper-faithful SET, is held to its own mode,
// teacher-forced (it drifts autoregressively: docs/estimators.md).
TEST(ShippedWeights, WalkEstimatorsFollowTheTruthInShadow) {
  const CollectSetup setup = shipped_setup();
  CollectOptions options;
  options.seconds = 10.0;
  for (int i = 0; i < 2; ++i) {
    const EpisodeRecording rec = record_episode(setup, options, "walk", collect_episode_seed("walk", 1001, i));
    ASSERT_FALSE(rec.fell);
    Dataset d;
    d.obs = rec.obs;
    d.priv = rec.priv;
    d.episode_start = {0};
    d.episode_tasks = {"walk"};
    for (const std::string name : {"set:walk", "mlp:walk", "set-tf:walk"}) {
      MadeEstimator made = make_estimator(name, setup.engine.root);
      const bool tf = name == "set-tf:walk";
      const TargetRmse r =
          offline_rmse(*made.estimator, d, {0}, tf ? FeedbackMode::TeacherForced : FeedbackMode::Autoregressive);
      EXPECT_LT(r.rmse[0], tf ? 0.003 : 0.005) << name << " episode " << i << ": h (m)";
      for (int k = 1; k < 4; ++k)
        EXPECT_LT(r.rmse[k], tf ? 0.12 : 0.15) << name << " episode " << i << ": velocity axis " << k << " (m/s)";
    }
  }
}

// In the loop: the estimator drives the policy through random commands and pushes, against the
// same episode with truth driving. (set-tf is a table row, not a driver: it drifts in the loop.)
TEST(ShippedWeights, SetAndMlpWalkDriveTheRobotThroughRandomCommandsWithoutFalling) {
  const CollectSetup setup = shipped_setup();
  auto tracking_vx = [](const EpisodeRecording& rec) {
    return std::sqrt(rec.tracking_sq[0] / std::max(1L, rec.tracking_count));  // stride-averaged true vx - command
  };
  for (int i = 0; i < 2; ++i) {
    const uint64_t seed = collect_episode_seed("walk", 1001, i);
    CollectOptions options;
    options.seconds = 10.0;
    const double truth_tracking = tracking_vx(record_episode(setup, options, "walk", seed));
    for (const std::string name : {"set:walk", "mlp:walk"}) {
      options.driver = name;
      const EpisodeRecording rec = record_episode(setup, options, "walk", seed);
      EXPECT_FALSE(rec.fell) << name << " episode " << i << " fell at " << rec.fell_at << " s";
      ASSERT_GT(rec.rows, 0);
      const double h = std::sqrt(rec.estimate_sq[0] / rec.rows), vx = std::sqrt(rec.estimate_sq[1] / rec.rows),
                   vy = std::sqrt(rec.estimate_sq[2] / rec.rows);
      EXPECT_LT(h, 0.01) << name;   // m; `none` is off by about 0.045
      EXPECT_LT(vx, 0.25) << name;  // m/s; `none` is off by about 1.0
      EXPECT_LT(vy, 0.25) << name;
      EXPECT_LT(tracking_vx(rec), truth_tracking + 0.3) << name << " episode " << i;  // `none`: about +0.8
    }
  }
}

}  // namespace set
