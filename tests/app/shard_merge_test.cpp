// Sharded evaluations: four shards of eval --scenario merged give the unsharded results.json and
// trial log byte for byte; a missing, doubled or foreign part is refused naming it. (The paper
// suite's shards are merged and compared through a real Slurm cluster: tests/lab/slurm_e2e.sh.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "app/cli.h"
#include "app/commands.h"
#include "tests/common/error_text.h"
#include "tests/common/temp_dir.h"

namespace set::cli {
namespace {

namespace fs = std::filesystem;

Command command_named(const std::string& name) {
  for (const auto& c : app::all_commands())
    if (c.name == name) return c;
  throw std::runtime_error("no subcommand " + name);
}

// "ok" or the usage error the command threw.
std::string run(const std::string& command, const std::vector<std::string>& argv) {
  const Command c = command_named(command);
  return test::error_text<UsageError>([&] { c.run(Args(c.flags, argv, c.positional)); }, "ok");
}

class ShardMerge : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario_ = (dir_.path / "short.json").string();
    std::ofstream(scenario_) << R"({"format": "set-inspector scenario 1", "name": "short", "seed": 4, "duration": 2.5,
      "events": [{"t": 0.5, "type": "command", "vx": {"uniform": [0.2, 0.6]}},
                 {"t": 1.5, "type": "push", "dv": {"uniform": [0.2, 0.5]}, "direction": "left"}]})";
  }
  std::vector<std::string> eval_args(const std::string& json, const std::string& shard = "",
                                     const std::string& seed = "9") const {
    std::vector<std::string> a = {"--scenario", scenario_, "--estimators", "truth,kf", "--trials", "6",
                                  "--seed",     seed,      "--quiet",      "--json", json};
    if (!shard.empty()) a.insert(a.end(), {"--shard", shard});
    return a;
  }
  std::string part(int i) const { return (dir_.path / ("part-" + std::to_string(i) + ".json")).string(); }
  test::TempDir dir_;
  std::string scenario_;
};

TEST_F(ShardMerge, FourMergedShardsAreByteIdenticalToTheUnshardedRun) {
  const fs::path whole = dir_.path / "whole.json", merged = dir_.path / "merged.json";
  ASSERT_EQ(run("eval", eval_args(whole.string())), "ok");
  for (int i = 0; i < 4; ++i) ASSERT_EQ(run("eval", eval_args(part(i), std::to_string(i) + "/4")), "ok");
  ASSERT_EQ(run("merge", {"--out", merged.string(), part(2), part(0), part(3), part(1)}), "ok");
  EXPECT_EQ(test::read_bytes(merged), test::read_bytes(whole));
  EXPECT_EQ(test::read_bytes(dir_.path / "merged.trials.jsonl"), test::read_bytes(dir_.path / "whole.trials.jsonl"));
  EXPECT_GT(test::read_bytes(whole).size(), 1000u);

  // A missing, a doubled and a foreign part are refused, naming them.
  const std::string out = (dir_.path / "bad.json").string();
  EXPECT_EQ(run("merge", {"--out", out, part(0), part(1), part(3)}),
            "shards missing: 2/4 (of " + part(0) + "'s run)");
  EXPECT_EQ(run("merge", {"--out", out, part(0), part(1), part(1), part(2), part(3)}),
            part(1) + ": shard 1/4 is there twice (also " + part(1) + ")");
  const std::string foreign = (dir_.path / "foreign.json").string();
  ASSERT_EQ(run("eval", eval_args(foreign, "3/4", "10")), "ok");
  EXPECT_EQ(run("merge", {"--out", out, part(0), part(1), part(2), foreign}),
            foreign + ": from another run than " + part(0) + " (its seed differs)");
  // A trial log with a trial of another shard in it is refused naming the log.
  const std::string log0 = (dir_.path / "part-0.trials.jsonl").string(),
                    log1 = (dir_.path / "part-1.trials.jsonl").string();
  const std::string kept = test::read_bytes(log0);
  std::ofstream(log0, std::ios::app) << test::read_bytes(log1).substr(0, test::read_bytes(log1).find('\n') + 1);
  const std::string mixed = run("merge", {"--out", out, part(0), part(1), part(2), part(3)});
  EXPECT_EQ(mixed.find(log0 + ": trial 1 (short, driver truth) is not one of this shard's"), 0u) << mixed;
  std::ofstream(log0) << kept;
  std::ofstream(dir_.path / "junk.json") << "{}";
  const std::string junk = run("merge", {"--out", out, part(0), (dir_.path / "junk.json").string()});
  EXPECT_NE(junk.find("junk.json: not a part"), std::string::npos) << junk;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ShardMerge, BadShardFlagsAreRefused) {
  EXPECT_EQ(run("eval", eval_args(part(0), "4/4")), "--shard: shard '4/4': I must be below N (shards count from 0)");
  std::vector<std::string> no_json = {"--scenario", scenario_, "--trials", "2", "--shard", "0/2"};
  EXPECT_EQ(run("eval", no_json), "--shard needs --json PART.json (the part that merge reads)");
  EXPECT_EQ(run("eval", {"--suite", "skills", "--shard", "0/2"}),
            "--shard has no effect with --suite skills (for --suite paper and --scenario)");
  EXPECT_EQ(run("eval", {"--suite", "paper", "--shard", "2/2", "--out", (dir_.path / "p").string()}),
            "--shard: shard '2/2': I must be below N (shards count from 0)");
  EXPECT_EQ(run("merge", {"--out", part(9)}), "give the parts to merge (PART ...)");
}

// collect: four shards merged are the unsharded dataset, file for file; a driver's estimate too.
TEST_F(ShardMerge, FourMergedCollectShardsAreTheUnshardedDataset) {
  const auto collect_args = [&](const fs::path& out, const std::string& shard = "", const std::string& seed = "5") {
    std::vector<std::string> a = {"--task", "walk",     "--episodes", "7",       "--seconds", "2",         "--seed",
                                  seed,     "--driver", "kf",         "--quiet", "--imu",     "--out",
                                  out.string()};
    if (!shard.empty()) a.insert(a.end(), {"--shard", shard});
    return a;
  };
  const fs::path whole = dir_.path / "whole", merged = dir_.path / "merged";
  ASSERT_EQ(run("collect", collect_args(whole)), "ok");
  std::vector<std::string> merge_args = {"--out", merged.string()};
  for (int i = 3; i >= 0; --i) {
    const fs::path p = dir_.path / ("cpart-" + std::to_string(i));
    ASSERT_EQ(run("collect", collect_args(p, std::to_string(i) + "/4")), "ok");
    merge_args.push_back(p.string());
  }
  ASSERT_EQ(run("merge", merge_args), "ok");
  int files = 0;
  for (const auto& f : fs::directory_iterator(whole)) {
    EXPECT_EQ(test::read_bytes(merged / f.path().filename()), test::read_bytes(f.path())) << f.path().filename();
    ++files;
  }
  EXPECT_GE(files, 11) << "obs, priv, episode_start, meta.json, estimate and the extras (the IMU's with --imu)";
  EXPECT_NE(test::read_bytes(whole / "meta.json").find("\"estimator_faults\""), std::string::npos);

  // A foreign part, and a part whose files do not agree, are refused naming them.
  const auto cpart = [&](int i) { return (dir_.path / ("cpart-" + std::to_string(i))).string(); };
  const fs::path foreign = dir_.path / "cforeign";
  ASSERT_EQ(run("collect", collect_args(foreign, "3/4", "6")), "ok");
  const std::string out = (dir_.path / "merged2").string();
  EXPECT_EQ(run("merge", {"--out", out, cpart(0), cpart(1), cpart(2), foreign.string()}),
            foreign.string() + ": from another run than " + cpart(0) + " (its seed differs)");
  std::ofstream(fs::path(cpart(2)) / "episodes.json") << R"([{"index": 2}])";
  const std::string broken = run("merge", {"--out", out, cpart(0), cpart(1), cpart(2), cpart(3)});
  EXPECT_EQ(broken.find(cpart(2) + ": episodes.json: "), 0u) << broken;
  EXPECT_FALSE(fs::exists(dir_.path / "merged2"));
  // --check refuses an existing --out, as the run itself would.
  EXPECT_EQ(run("collect", collect_args(whole, "", "5")),
            "--out: " + whole.string() + " exists already (choose another, or --force to replace it)");
}

}  // namespace
}  // namespace set::cli
