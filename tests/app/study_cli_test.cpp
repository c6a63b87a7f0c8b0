// `scaling` and `exposure` on the command line: bad flags, sizes above the data, data not driven by
// the truth and an output folder whose parent is missing are refused with a message naming what
// is wrong, before any work.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/commands.h"
#include "tests/app/command_answer.h"
#include "estimator/dataset.h"
#include "tests/common/temp_dir.h"
#include "tests/estimator/synthetic_data.h"

namespace set::cli {
namespace {

namespace fs = std::filesystem;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(StudyCli, BadFlagsAreRefusedNamingTheFlag) {
  const test::TempDir dir;
  const fs::path data = dir.path / "data";
  save_dataset(data, test::synthetic_dataset(12, 30, 2));
  const std::string out = (dir.path / "study").string();
  const std::vector<std::string> base = {"--data", data.string(), "--out", out, "--quiet"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> argv = base;
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  };
  EXPECT_TRUE(contains(answer_of("scaling", {"--out", out, "--sizes", "4,8"}), "--data DIR[,DIR2...] is required"));
  EXPECT_TRUE(contains(answer_of("scaling", {"--data", data.string(), "--sizes", "4,8"}), "--out DIR is required"));
  EXPECT_TRUE(contains(answer_of("scaling", base), "--sizes N1,N2,... is required"));
  const std::string word = answer_of("scaling", with({"--sizes", "4,lots"}));
  EXPECT_TRUE(contains(word, "--sizes: 'lots' is not a whole number")) << word;
  const std::string order = answer_of("scaling", with({"--sizes", "8,4"}));
  EXPECT_TRUE(contains(order, "--sizes: must ascend, each once (8 before 4)")) << order;
  const std::string one = answer_of("scaling", with({"--sizes", "8"}));
  EXPECT_TRUE(contains(one, "at least two sizes")) << one;
  const std::string empty = answer_of("scaling", with({"--sizes", "4,,8"}));
  EXPECT_TRUE(contains(empty, "--sizes")) << empty;
  const std::string steps = answer_of("scaling", with({"--sizes", "4,8", "--steps", "0"}));
  EXPECT_TRUE(contains(steps, "--steps")) << steps;
  const std::string trials = answer_of("scaling", with({"--sizes", "4,8", "--trials", "-1"}));
  EXPECT_TRUE(contains(trials, "--trials")) << trials;
  const std::string scenario = answer_of("scaling", with({"--sizes", "4,8", "--scenarios", "no-such-scenario"}));
  EXPECT_TRUE(contains(scenario, "no scenario for the in-loop task 'no-such-scenario'")) << scenario;
  const std::string episodes = answer_of("exposure", with({"--episodes", "2"}));
  EXPECT_TRUE(contains(episodes, "--episodes")) << episodes;
  EXPECT_FALSE(fs::exists(out)) << "nothing written for a refused command";
}

TEST(StudyCli, SizesAboveTheDataAndDataNotDrivenByTheTruthAreRefusedBeforeAnyWork) {
  const test::TempDir dir;
  const fs::path data = dir.path / "data";
  save_dataset(data, test::synthetic_dataset(12, 30, 2));
  const std::string out = (dir.path / "study").string();
  const std::string big =
      answer_of("scaling", {"--data", data.string(), "--out", out, "--sizes", "4,50", "--trials", "0", "--quiet"});
  EXPECT_TRUE(contains(big, "size 50 is more than the 11 training episodes the data holds (12 episodes, 1 held out"))
      << big;
  const std::string exposure =
      answer_of("exposure", {"--data", data.string(), "--out", out, "--episodes", "40", "--quiet"});
  EXPECT_TRUE(contains(exposure, "size 40 is more than")) << exposure;
  EXPECT_FALSE(fs::exists(out));

  Dataset driven = test::synthetic_dataset(12, 30, 2);
  driven.meta["driver"] = "set:walk";
  const fs::path set_driven = dir.path / "set-driven";
  save_dataset(set_driven, driven);
  const std::string truth =
      answer_of("scaling", {"--data", set_driven.string(), "--out", out, "--sizes", "4,8", "--trials", "0", "--quiet"});
  EXPECT_TRUE(contains(truth, "holds data collected with set:walk driving")) << truth;

  const std::string missing = (dir.path / "no" / "such" / "study").string();
  const std::string parent =
      answer_of("scaling", {"--data", data.string(), "--out", missing, "--sizes", "4,8", "--quiet"});
  EXPECT_TRUE(contains(parent, "--out: cannot write")) << parent;
  EXPECT_FALSE(fs::exists(dir.path / "no")) << "no parent folder was created";
  const std::string nodata =
      answer_of("scaling", {"--data", (dir.path / "nothing").string(), "--out", out, "--sizes", "4,8", "--quiet"});
  EXPECT_TRUE(contains(nodata, "nothing")) << nodata;
}

}  // namespace
}  // namespace set::cli
