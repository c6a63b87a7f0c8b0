// The flip trajectory optimizer (engine/lab/tuning/): the checkpointed cross-entropy method
// resuming to the same bits, its checkpoint's errors, and a tiny search over real rollouts that is
// the same for a seed whatever the thread count and when resumed.
#include "engine/lab/tuning/flip_trajopt.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "common/paths.h"
#include "common/random.h"
#include "engine/lab/evaluation/trials.h"
#include "engine/lab/tuning/cem_search.h"
#include "engine/lab/tuning/flip_plan_space.h"

namespace set {

namespace {

std::filesystem::path temp_file(const std::string& name) { return std::filesystem::temp_directory_path() / name; }

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A noisy bowl: each candidate's noise comes from its iteration and index, as rollouts do.
double bowl(const std::vector<double>& x, int iteration, int candidate) {
  Rng rng(derive_seed("bowl", static_cast<uint64_t>(iteration), static_cast<uint64_t>(candidate)));
  double s = 0;
  for (size_t i = 0; i < x.size(); ++i)
    s -= (x[i] - 0.3 * static_cast<double>(i)) * (x[i] - 0.3 * static_cast<double>(i));
  return s + 0.01 * rng.normal();
}

CemState bowl_start() {
  CemState s;
  s.mean = {1.0, -1.0, 0.5};
  s.stddev = {0.5, 0.5, 0.5};
  return s;
}

}  // namespace

TEST(CemSearch, ResumedFromACheckpointGivesTheSameBitsAsOneRun) {
  const std::vector<std::array<double, 2>> bounds{{-2, 2}, {-2, 2}, {-2, 2}};
  CemOptions options;
  options.population = 12;
  options.elites = 3;
  options.threads = 2;
  options.seed = 9;
  const auto file = temp_file("set_cem_resume.json");
  CemState straight = bowl_start();
  for (int i = 0; i < 5; ++i) {
    straight = cem_search_step(straight, bounds, bowl, options);
    if (i == 1) save_cem_state(straight, {{"run", "bowl"}}, file);
  }
  nlohmann::json meta;
  CemState resumed = load_cem_state(file, &meta);
  EXPECT_EQ(meta, nlohmann::json({{"run", "bowl"}}));
  EXPECT_EQ(resumed.iteration, 2);
  options.threads = 1;
  for (int i = 2; i < 5; ++i) resumed = cem_search_step(resumed, bounds, bowl, options);
  EXPECT_EQ(resumed.mean, straight.mean);
  EXPECT_EQ(resumed.stddev, straight.stddev);
  EXPECT_EQ(resumed.best, straight.best);
  EXPECT_EQ(resumed.best_score, straight.best_score);
  ASSERT_EQ(resumed.history.size(), straight.history.size());
  for (size_t i = 0; i < straight.history.size(); ++i)
    EXPECT_EQ(resumed.history[i].elite_mean, straight.history[i].elite_mean);
  EXPECT_GT(straight.mean[1], bowl_start().mean[1] + 0.4);  // it does search: towards 0.3 from -1
  std::filesystem::remove(file);
}

TEST(CemSearch, CheckpointErrorsNameTheFile) {
  const auto file = temp_file("set_cem_bad.json");
  std::filesystem::remove(file);
  auto expect_error = [&](const std::string& what) {
    try {
      load_cem_state(file, nullptr);
      ADD_FAILURE() << "loaded a checkpoint that is " << what;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("set_cem_bad.json"), std::string::npos) << e.what();
    }
  };
  expect_error("missing");
  std::ofstream(file) << "{\"mean\": [1]}";
  expect_error("without its format");
  save_cem_state(bowl_start(), {}, file);
  nlohmann::json j = nlohmann::json::parse(read_text(file));
  j["stddev"] = {1.0};
  std::ofstream(file) << j.dump();
  expect_error("of mismatched lengths");
  std::ofstream(file) << "{not json";
  expect_error("not JSON");
  CemState s = bowl_start();
  EXPECT_THROW(cem_search_step(s, {{-1, 1}}, bowl, CemOptions{}), std::invalid_argument);
  std::filesystem::remove(file);
}

// Two iterations of two candidates on one rollout each: run through on two threads, and run one
// iteration on one thread then resumed; the checkpoints and the chosen plans are the same bits.
TEST(FlipTrajopt, TinySearchIsTheSameForASeedAndWhenResumed) {
  const TrialSetup setup = load_trial_setup(project_root());
  FlipTrajoptOptions o;
  o.cem.population = 2;
  o.cem.elites = 1;
  o.cem.iterations = 2;
  o.cem.threads = 2;
  o.cem.seed = 3;
  o.rollouts = 1;
  o.final_rollouts = 1;
  o.knots = 3;
  const FlipConfig start = trajopt_start_plan(load_flip_config(project_root() / "configs/skills/sideflip.json"), o);
  const auto through = temp_file("set_trajopt_through.json"), resumed = temp_file("set_trajopt_resumed.json");
  o.checkpoint = through;
  int reported = 0;
  const FlipTrajoptResult a = run_flip_trajopt(setup, Skill::Sideflip, start, o, [&](const FlipTrajoptProgress& p) {
    ++reported;
    EXPECT_EQ(p.mean->rollouts, 1);
  });
  EXPECT_EQ(reported, 2);
  o.checkpoint = resumed;
  o.cem.threads = 1;
  o.cem.iterations = 1;
  run_flip_trajopt(setup, Skill::Sideflip, start, o);
  o.cem.iterations = 2;
  o.resume = true;
  const FlipTrajoptResult b = run_flip_trajopt(setup, Skill::Sideflip, start, o);
  EXPECT_EQ(read_text(through), read_text(resumed));
  EXPECT_EQ(dense_plan_vector(a.best), dense_plan_vector(b.best));
  EXPECT_EQ(a.start_score.reward, b.start_score.reward);
  EXPECT_EQ(a.mean_score.reward, b.mean_score.reward);
  o.cem.seed = 4;
  try {
    run_flip_trajopt(setup, Skill::Sideflip, start, o);
    ADD_FAILURE() << "resumed another seed's checkpoint";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("another run"), std::string::npos) << e.what();
  }
  std::filesystem::remove(through);
  std::filesystem::remove(resumed);
}

}  // namespace set
