// The estimator factory: names and variants, weight files, fallbacks, clear errors, Episode wiring,
// and the shipped walking weights driving the robot in the loop.
#include <gtest/gtest.h>

#include <fstream>

#include <unistd.h>

#include "common/paths.h"
#include "engine/collect/collector.h"
#include "engine/collect/provenance.h"
#include "engine/episode.h"
#include "engine/estimator_factory.h"
#include "engine/evaluation/trials.h"
#include "estimator/io/safetensors.h"
#include "estimator/mlp/mlp_model.h"
#include "estimator/set/set_model.h"

namespace set {

namespace {

namespace fs = std::filesystem;

Normalization unit_normalization() {
  Normalization n;
  n.obs_mean.assign(kObsDim, 0.f);
  n.obs_std.assign(kObsDim, 1.f);
  n.priv_mean = {0.25f, 0.f, 0.f, 0.f};
  n.priv_std = {0.01f, 0.5f, 0.5f, 0.5f};
  return n;
}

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

// The shipped walking weights (assets/weights/*-walk.safetensors), each driving the policy in the
// loop through random commands and pushes, on episodes no dataset holds (seed 1001).
TEST(ShippedWeights, EachWalkEstimatorDrivesTheRobotThroughRandomCommandsWithoutFalling) {
  CollectSetup setup;
  setup.root = project_root();
  setup.engine = load_engine_config(setup.root);
  setup.policy = policy_config_for(setup.engine);
  for (const std::string name : {"set:walk", "set-tf:walk", "mlp:walk"}) {
    CollectOptions options;
    options.driver = name;
    options.seconds = 10.0;
    for (int i = 0; i < 2; ++i) {
      const EpisodeRecording rec = record_episode(setup, options, "walk", collect_episode_seed("walk", 1001, i));
      EXPECT_FALSE(rec.fell) << name << " episode " << i << " fell at " << rec.fell_at << " s";
      ASSERT_GT(rec.rows, 0);
      const double h_rmse = std::sqrt(rec.estimate_sq[0] / rec.rows);
      const double vx_rmse = std::sqrt(rec.estimate_sq[1] / rec.rows);
      EXPECT_LT(h_rmse, 0.02) << name;   // m, in the loop
      EXPECT_LT(vx_rmse, 0.2) << name;  // m/s
    }
  }
}

}  // namespace set
