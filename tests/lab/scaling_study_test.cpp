// The scaling study and the exposure-bias table (engine/lab/scaling/) on a few short jump episodes
// collected here and tiny budgets: the nested draw, the table and figure, a re-run after a cut-off
// (finished jobs skipped, the same bytes), sizes above the data refused before any work, a folder of
// other settings refused, and the exposure table's methods.
#include "engine/lab/scaling/scaling_study.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/paths.h"
#include "engine/lab/collect/collector.h"
#include "engine/lab/scaling/exposure_study.h"
#include "engine/lab/scaling/study_draw.h"
#include "tests/common/csv_file.h"
#include "tests/common/error_text.h"
#include "tests/common/temp_dir.h"

namespace set {
namespace {

namespace fs = std::filesystem;

// 14 truth-driven jump episodes of 3 s (with skill rows), collected once for every test here.
const fs::path& tiny_jump_data() {
  static const std::unique_ptr<test::TempDir> dir = [] {
    auto d = std::make_unique<test::TempDir>();
    CollectOptions o = collect_options(project_root());
    o.task = "jump";
    o.episodes = 14;
    o.seconds = 3.0;
    o.seed = 5;
    o.threads = 2;
    o.progress = false;
    o.stand_up = false;
    o.design.hold_seconds = {0.5, 1.0};
    DatasetWriter w(d->path / "jump", false);
    w.commit(collect(load_collect_setup(project_root()), o));
    return d;
  }();
  static const fs::path data = dir->path / "jump";
  return data;
}

// A training config of configs/training/<name>.json made tiny: one block of width 16, context 4
// for SET, 32 wide for the MLP, small batches and validations.
fs::path tiny_config(const fs::path& dir, const std::string& name) {
  std::ifstream in(project_root() / "configs" / "training" / (name + ".json"));
  nlohmann::json j = nlohmann::json::parse(in);
  if (j["model"] == "set") {
    j["architecture"]["d_model"] = 16;
    j["architecture"]["heads"] = 2;
    j["architecture"]["blocks"] = 1;
    j["architecture"]["context"] = 4;
  } else {
    j["architecture"]["width"] = 32;
    j["architecture"]["layers"] = 2;
    j["architecture"]["history"] = 3;
  }
  j["batch_size"] = 8;
  j["chunk_size"] = 4;
  j["val_windows"] = 16;
  const fs::path file = dir / (name + "-tiny.json");
  std::ofstream(file) << j.dump(1);
  return file;
}

ScalingOptions tiny_study(const fs::path& scratch, const fs::path& out, std::vector<int> sizes, int trials = 0) {
  ScalingOptions o;
  o.study.root = project_root();
  o.study.data = {tiny_jump_data()};
  o.study.out = out;
  o.study.test_episodes = 3;
  o.study.seed = 2;
  o.study.budget.steps = 4;
  o.study.budget.patience = 0;
  o.study.budget.threads = 1;
  o.study.in_loop.trials = trials;
  o.sizes = std::move(sizes);
  o.set_config = tiny_config(scratch, "set");
  o.mlp_config = tiny_config(scratch, "mlp");
  return o;
}

std::vector<int> ints(const nlohmann::json& j) { return j.get<std::vector<int>>(); }

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

TEST(ScalingStudy, TheDrawIsNestedSeededAndKeepsTheTestEpisodesOut) {
  const StudyDraw a = draw_study_episodes(50, 5, 7), b = draw_study_episodes(50, 5, 7),
                  c = draw_study_episodes(50, 5, 8);
  EXPECT_EQ(a.test, b.test);
  EXPECT_EQ(a.pool, b.pool);
  EXPECT_NE(a.pool, c.pool) << "another seed, another shuffle";
  ASSERT_EQ(a.test.size(), 5u);
  ASSERT_EQ(a.pool.size(), 45u);
  const std::vector<int> small = a.training(10), large = a.training(30), all = a.training(45);
  EXPECT_TRUE(std::includes(large.begin(), large.end(), small.begin(), small.end()));
  EXPECT_TRUE(std::includes(all.begin(), all.end(), large.begin(), large.end()));
  for (int e : a.test) EXPECT_EQ(std::count(all.begin(), all.end(), e), 0) << "test episode " << e << " trains";
  EXPECT_THROW(a.training(46), std::invalid_argument);
  EXPECT_THROW(draw_study_episodes(5, 5, 1), std::invalid_argument);
  EXPECT_THROW(draw_study_episodes(5, 0, 1), std::invalid_argument);
  EXPECT_EQ(default_test_episodes(300), 30);
  EXPECT_EQ(default_test_episodes(4), 1);
  EXPECT_EQ(default_test_episodes(100000), 200);
}

TEST(ScalingStudy, WritesItsTableCsvAndFigureOnNestedSubsets) {
  const test::TempDir dir;
  const ScalingOptions o = tiny_study(dir.path, dir.path / "study", {4, 8}, 1);
  const ScalingResult r = run_scaling_study(o);
  ASSERT_TRUE(r.finished);
  EXPECT_EQ(r.jobs_run, (std::vector<std::string>{"set-4", "mlp-4", "set-8", "mlp-8"}));

  const std::string table = test::read_bytes(r.table);
  for (const char* part : {"## Training", "## Shadow RMSE on the held-out episodes, whole episodes",
                           "## Shadow RMSE on the held-out episodes, skill rows", "## In-loop RMSE",
                           "configs/scenarios/jump.json", "| 8 | vx (m/s) |", "scaling.png"})
    EXPECT_NE(table.find(part), std::string::npos) << part << "\n" << table;
  const test::CsvFile csv = test::read_csv_file(r.csv);
  EXPECT_EQ(csv.header,
            "measure,episodes,target,set_rmse,set_low,set_high,mlp_rmse,mlp_low,mlp_high,difference,difference_low,"
            "difference_high,verdict,set_ticks,mlp_ticks,records");
  EXPECT_EQ(csv.rows, 4 * 2 * 4) << "4 measures x 2 sizes x 4 targets (n/a where a size has no records)";
  EXPECT_GT(fs::file_size(r.figure), 10000u);
  const std::string png = test::read_bytes(r.figure);
  EXPECT_EQ(png.substr(1, 3), "PNG");

  // The subsets on disk: the smaller inside the larger, neither holding a test episode.
  const nlohmann::json settings = read_json(o.study.out / "study.json");
  const std::string scenario_hash = settings.at("in_loop").at("scenario_hashes").at("jump").get<std::string>();
  EXPECT_EQ(scenario_hash.size(), 16u) << "what the trials play is recorded: " << scenario_hash;
  const std::vector<int> test_episodes = ints(settings.at("test_episodes"));
  EXPECT_EQ(test_episodes.size(), 3u);
  const std::vector<int> four = ints(read_json(o.study.out / "subsets" / "4" / "meta.json").at("study_episodes"));
  const std::vector<int> eight = ints(read_json(o.study.out / "subsets" / "8" / "meta.json").at("study_episodes"));
  EXPECT_EQ(four.size(), 4u);
  EXPECT_EQ(eight.size(), 8u);
  EXPECT_TRUE(std::includes(eight.begin(), eight.end(), four.begin(), four.end()));
  for (int e : test_episodes) EXPECT_EQ(std::count(eight.begin(), eight.end(), e), 0);
  EXPECT_EQ(load_dataset(o.study.out / "subsets" / "8").episodes(), 8);

  // Every job scored the same test episodes; the in-loop trial is there.
  const JobScores set8 = JobScores::from_json(read_json(o.study.out / "jobs" / "set-8.json"));
  EXPECT_EQ(set8.autoregressive.size(), 3u);
  EXPECT_EQ(set8.teacher_forced.size(), 3u);
  ASSERT_EQ(set8.in_loop.size(), 1u);
  EXPECT_EQ(set8.in_loop[0].task, "jump");
  EXPECT_EQ(set8.in_loop[0].whole.size(), 1u);
  EXPECT_GT(set8.in_loop[0].whole[0].ticks, 0);
}

TEST(ScalingStudy, AReRunAfterACutOffSkipsFinishedJobsAndGivesTheSameBytes) {
  const test::TempDir dir;
  const ScalingResult whole = run_scaling_study(tiny_study(dir.path, dir.path / "whole", {4, 8}));
  ASSERT_TRUE(whole.finished);

  ScalingOptions cut = tiny_study(dir.path, dir.path / "cut", {4, 8});
  // Polled between jobs and after every training step: after set-4 is finished, the poll before mlp-4
  // and those after its first two steps; the third stops it mid-training.
  int polls = 0;
  const fs::path first_job = dir.path / "cut" / "jobs" / "set-4.json";
  cut.study.stop = [&] { return fs::exists(first_job) && ++polls == 3; };
  const ScalingResult stopped = run_scaling_study(cut);
  EXPECT_FALSE(stopped.finished);
  EXPECT_EQ(stopped.jobs_run, std::vector<std::string>{"set-4"});
  EXPECT_TRUE(fs::exists(dir.path / "cut" / "jobs" / "set-4.json"));
  EXPECT_FALSE(fs::exists(dir.path / "cut" / "jobs" / "mlp-4.json"));
  EXPECT_TRUE(fs::exists(dir.path / "cut" / "jobs" / "mlp-4.safetensors.partial.state")) << "cut off mid-training";
  EXPECT_FALSE(fs::exists(dir.path / "cut" / "scaling.md"));

  cut.study.stop = nullptr;
  const ScalingResult resumed = run_scaling_study(cut);
  ASSERT_TRUE(resumed.finished);
  EXPECT_EQ(resumed.jobs_run, (std::vector<std::string>{"mlp-4", "set-8", "mlp-8"})) << "set-4 is not run again";
  EXPECT_EQ(test::read_bytes(resumed.table), test::read_bytes(whole.table));
  EXPECT_EQ(test::read_bytes(resumed.csv), test::read_bytes(whole.csv));
  EXPECT_EQ(test::read_bytes(resumed.figure), test::read_bytes(whole.figure));
  EXPECT_EQ(test::read_bytes(dir.path / "cut" / "jobs" / "mlp-4.json"),
            test::read_bytes(dir.path / "whole" / "jobs" / "mlp-4.json"));

  const ScalingResult again = run_scaling_study(cut);
  EXPECT_TRUE(again.jobs_run.empty()) << "every job finished: nothing runs";
  EXPECT_EQ(test::read_bytes(again.table), test::read_bytes(whole.table));
}

TEST(ScalingStudy, SizesAboveTheDataAreRefusedBeforeAnyWork) {
  const test::TempDir dir;
  const fs::path out = dir.path / "study";
  const std::string error = test::error_text<std::invalid_argument>([&] {
    run_scaling_study(tiny_study(dir.path, out, {4, 12}));
  });
  EXPECT_NE(error.find("size 12 is more than the 11 training episodes the data holds (14 episodes, 3 held out"),
            std::string::npos)
      << error;
  EXPECT_FALSE(fs::exists(out)) << "nothing written";
  const std::string small = test::error_text<std::invalid_argument>([&] {
    run_scaling_study(tiny_study(dir.path, out, {2, 4}));
  });
  EXPECT_NE(small.find("at least 3 episodes"), std::string::npos) << small;
  const std::string order = test::error_text<std::invalid_argument>([&] {
    run_scaling_study(tiny_study(dir.path, out, {8, 4}));
  });
  EXPECT_NE(order.find("must ascend"), std::string::npos) << order;
  EXPECT_FALSE(fs::exists(out));
}

TEST(ScalingStudy, AFolderOfAStudyWithOtherSettingsIsRefused) {
  const test::TempDir dir;
  ScalingOptions o = tiny_study(dir.path, dir.path / "study", {4, 5});
  ASSERT_TRUE(run_scaling_study(o).finished);
  o.study.budget.steps = 5;
  const std::string error = test::error_text<std::invalid_argument>([&] { run_scaling_study(o); });
  EXPECT_NE(error.find("holds a study with other settings (budget, methods)"), std::string::npos) << error;
  o.study.budget.steps = 4;
  o.sizes = {4, 5, 6};  // more sizes of the same study: the finished ones are reused
  const ScalingResult more = run_scaling_study(o);
  EXPECT_EQ(more.jobs_run, (std::vector<std::string>{"set-6", "mlp-6"}));
}

TEST(ExposureStudy, WritesEveryMethodTeacherForcedAndAutoregressiveWithSetTfSharingItsTraining) {
  const test::TempDir dir;
  ExposureOptions o;
  o.study.root = project_root();
  o.study.data = {tiny_jump_data()};
  o.study.out = dir.path / "exposure";
  o.study.test_episodes = 3;
  o.study.budget.steps = 2;
  o.study.budget.patience = 0;
  o.study.budget.threads = 2;
  o.episodes = 6;
  const ExposureResult r = run_exposure_study(o);
  ASSERT_TRUE(r.finished);
  EXPECT_EQ(r.jobs_run, (std::vector<std::string>{"set-noise-0-6", "set-noise-0.1-6", "set-noise-0.3-6",
                                                  "set-noise-1-6", "set-unroll-6", "set-nofeedback-6", "mlp-6"}))
      << "set-tf is set.json without noise: the same training as set-noise-0";
  const JobScores tf = JobScores::from_json(read_json(o.study.out / "jobs" / "set-tf-6.json"));
  EXPECT_EQ(tf.shared_with, "set-noise-0");
  const std::string table = test::read_bytes(r.table);
  for (const char* part : {"SET, feedback noise 0 ", "SET, feedback noise 0.1", "SET, feedback noise 0.3",
                           "SET, feedback noise 1", "SET unrolled", "SET without feedback", "set-tf (purely", "| MLP |",
                           "## vx (m/s)", "skill rows TF", "are one training"})
    EXPECT_NE(table.find(part), std::string::npos) << part << "\n" << table;

  std::ifstream in(r.csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("method,rows,target,teacher_forced,autoregressive,gap", 0), 0u) << line;
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    ASSERT_GE(cells.size(), 6u) << line;
    if (cells[0] == "mlp" || cells[0] == "set-nofeedback") {
      EXPECT_EQ(cells[3], cells[4]) << "nothing fed back: teacher-forced and autoregressive agree: " << line;
    }
    if (cells[0] == "set-noise-0" && cells[2] == "vx") {
      EXPECT_NE(cells[3], cells[4]) << line;
    }
  }
  EXPECT_EQ(rows, 8 * 4) << "8 methods x 4 targets";
}

}  // namespace
}  // namespace set
