// The command line: every subcommand's --help names each of its flags, and flag parsing refuses
// what it cannot read with a message naming the flag.
#include "app/cli.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "app/commands.h"
#include "tests/app/command_answer.h"
#include "estimator/dataset.h"
#include "estimator/io/safetensors.h"
#include "tests/common/error_text.h"
#include "tests/common/temp_dir.h"
#include "tests/estimator/synthetic_data.h"

namespace set::cli {
namespace {

Command command_named(const std::string& name) {
  for (const auto& c : app::all_commands())
    if (c.name == name) return c;
  throw std::runtime_error("no subcommand " + name);
}

std::string usage_error(const Command& c, const std::vector<std::string>& argv) {
  return test::error_text<UsageError>(
      [&] {
        Args args(c.flags, argv);
        double x = 0;
        if (args.has("seconds")) args.read("seconds", x, 0.01, 3600);
      },
      "");
}

TEST(Cli, EverySubcommandHasAUniqueNameAndAHelpTextListingEachFlag) {
  std::set<std::string> names;
  for (const auto& c : app::all_commands()) {
    EXPECT_TRUE(names.insert(c.name).second) << c.name << " twice";
    EXPECT_NE(c.run, nullptr) << c.name;
    EXPECT_FALSE(c.summary.empty()) << c.name;
    const std::string text = usage(c);
    EXPECT_EQ(text.find("usage: set-inspector " + c.name), 0u) << text;
    std::set<std::string> flags;
    for (const auto& f : c.flags) {
      EXPECT_TRUE(flags.insert(f.name).second) << c.name << " --" << f.name << " twice";
      EXPECT_NE(text.find("--" + f.name), std::string::npos) << c.name << " --" << f.name;
    }
  }
  EXPECT_EQ(names, (std::set<std::string>{"serve", "demo", "collect", "train", "eval", "merge", "record", "tune",
                                          "scaling", "exposure"}));
}

TEST(Cli, SharedFlagsAreSpelledAlikeInEverySubcommand) {
  for (const auto& c : app::all_commands())
    for (const auto& f : c.flags) {
      if (f.name == "seed") {
        EXPECT_EQ(f.value_name, "S") << c.name;
      } else if (f.name == "threads") {
        EXPECT_EQ(f.value_name, "N") << c.name;
      } else if (f.name == "quiet") {
        EXPECT_EQ(f.help, "no progress bar") << c.name;
      }
    }
}

TEST(Cli, DefaultsInlineValuesAndSwitchesAreRead) {
  const Command demo = command_named("demo");
  Args defaults(demo.flags, {});
  EXPECT_EQ(defaults.str("seconds"), "12");
  Args given(demo.flags, {"--seconds=2.5", "--seed", "9"});
  double seconds = 0;
  uint64_t seed = 0;
  given.read("seconds", seconds, 0.01, 3600);
  given.read("seed", seed, 0, 1LL << 62);
  EXPECT_EQ(seconds, 2.5);
  EXPECT_EQ(seed, 9u);
  EXPECT_TRUE(Args(demo.flags, {"--help"}).help());
  Args quiet(command_named("collect").flags, {"--quiet"});
  EXPECT_TRUE(quiet.on("quiet"));
  EXPECT_FALSE(quiet.on("force"));
}

TEST(Cli, BadFlagsAreRefusedNamingTheFlag) {
  const Command demo = command_named("demo");
  EXPECT_NE(usage_error(demo, {"--bogus"}).find("unknown flag --bogus"), std::string::npos);
  EXPECT_NE(usage_error(demo, {"--seconds"}).find("--seconds needs a value"), std::string::npos);
  EXPECT_NE(usage_error(demo, {"--seconds", "abc"}).find("--seconds expects a number, got 'abc'"), std::string::npos);
  EXPECT_NE(usage_error(demo, {"--seconds", "1e9"}).find("outside [0.01, 3600]"), std::string::npos);
  EXPECT_NE(usage_error(demo, {"--seconds", "nan"}).find("expects a number"), std::string::npos);
  EXPECT_NE(usage_error(demo, {"stray"}).find("unexpected argument 'stray'"), std::string::npos);
  const Command collect = command_named("collect");
  EXPECT_NE(usage_error(collect, {"--quiet=1"}).find("--quiet takes no value"), std::string::npos);
  Args seed(demo.flags, {"--seed", "1.5"});
  uint64_t s = 0;
  EXPECT_THROW(seed.read("seed", s, 0, 10), UsageError);
  EXPECT_EQ(usage_error(demo, {"--seconds", "3"}), "");
}

TEST(Cli, AFlagGivenTwiceAndAFlagAModeDoesNotReadAreRefused) {
  const Command demo = command_named("demo");
  EXPECT_NE(usage_error(demo, {"--seed", "1", "--seed=2"}).find("flag --seed is given twice"), std::string::npos);
  const Command eval = command_named("eval");
  const auto refused = [&](std::vector<std::string> argv) {
    try {
      eval.run(Args(eval.flags, argv));
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refused({"--scenario", "walk", "--trials", "1", "--skills", "jump"}),
            "--skills has no effect with --scenario");
  EXPECT_EQ(refused({"--suite", "paper", "--out", "x", "--skills", "jump"}),
            "--skills has no effect with --suite paper (configs/evaluation/paper.json names them)");
  EXPECT_EQ(refused({"--suite", "paper", "--out", "x", "--estimators", "truth"}),
            "--estimators: 'truth' is a row of the suite already");
  EXPECT_EQ(refused({"--suite", "skills", "--json", "x.json"}),
            "--json has no effect with --suite skills (they are for --scenario)");
  EXPECT_EQ(refused({"--suite", "locomotion", "--out", "x"}),
            "--out has no effect with --suite locomotion (it is for --suite paper, speeds)");
  EXPECT_EQ(refused({"--scenario", "walk", "--trials", "1", "--condition", "windy"}),
            "--condition: 'windy' is neither nominal nor stress");
  EXPECT_EQ(refused({"--suite", "skills", "--condition", "stress"}),
            "--condition has no effect with --suite skills (they are for --scenario)");
  const Command tune = command_named("tune");
  const std::string elites = [&] {
    try {
      tune.run(Args(tune.flags, {"--population", "4", "--elites", "5"}));
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  }();
  EXPECT_EQ(elites, "--elites = 5 is outside [1, 4]");
}

TEST(Cli, TheRootFlagIsTakenOnceFromTheFront) {
  std::vector<std::string> argv = {"--root", "/data", "eval", "--root", "x"};
  EXPECT_EQ(take_root_flag(argv), "/data");
  EXPECT_EQ(argv, (std::vector<std::string>{"eval", "--root", "x"}));
  argv = {"--root=/data", "demo"};
  EXPECT_EQ(take_root_flag(argv), "/data");
  argv = {"demo"};
  EXPECT_EQ(take_root_flag(argv), std::nullopt);
  for (std::vector<std::string> bad : {std::vector<std::string>{"--root", "a", "--root", "b", "demo"},
                                       std::vector<std::string>{"--root"}, std::vector<std::string>{"--root=", "x"}})
    EXPECT_THROW(take_root_flag(bad), UsageError) << bad[0];
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(CliInputs, BadScenariosAreRefusedCleanlyByEval) {
  test::TempDir dir;
  const std::string unknown = (dir.path / "unknown-key.json").string(), deep = (dir.path / "deep.json").string();
  std::ofstream(unknown) << R"({"format":"set-inspector scenario 1","seed":1,"duration":1,"foo":1})";
  std::ofstream(deep) << R"({"format":"set-inspector scenario 1","seed":1,"duration":1,"events":)"
                      << std::string(30000, '[') << std::string(30000, ']') << "}";
  const std::string a = answer_of("eval", {"--scenario", unknown, "--estimators", "truth", "--trials", "1", "--quiet"});
  EXPECT_TRUE(contains(a, "foo: unknown field")) << a;
  const std::string b = answer_of("eval", {"--scenario", deep, "--estimators", "truth", "--trials", "1", "--quiet"});
  EXPECT_TRUE(contains(b, "nested deeper than 256 levels")) << b;
}

TEST(CliInputs, OutputsAreCheckedBeforeAnyWorkAndMissingParentsAreNeverCreated) {
  test::TempDir dir;
  const std::string missing = (dir.path / "no" / "such" / "folder").string();
  // Each would run for hours if its output were checked only at the end.
  const std::string json = answer_of("eval", {"--scenario", "walk", "--estimators", "truth", "--trials", "100000",
                                              "--quiet", "--json", missing + "/results.json"});
  EXPECT_TRUE(contains(json, "--json: cannot write")) << json;
  const std::string paper =
      answer_of("eval", {"--suite", "paper", "--trials", "100000", "--quiet", "--out", missing + "/report"});
  EXPECT_TRUE(contains(paper, "--out: cannot write") && contains(paper, "does not exist")) << paper;
  const std::string speeds =
      answer_of("eval", {"--suite", "speeds", "--trials", "100000", "--quiet", "--out", missing});
  EXPECT_TRUE(contains(speeds, "--out: cannot write")) << speeds;
  const std::string collect = answer_of("collect", {"--episodes", "100000", "--quiet", "--out", missing + "/data"});
  EXPECT_TRUE(contains(collect, "--out: cannot write") && contains(collect, "does not exist")) << collect;
  EXPECT_FALSE(std::filesystem::exists(dir.path / "no")) << "no parent folder was created";
}

// eval --suite speeds --out DIR: the table (a row per configured speed, the command that made it)
// and its figure.
TEST(CliInputs, TheSpeedSweepWritesItsTableAndFigure) {
  test::TempDir dir;
  ASSERT_EQ(answer_of("eval", {"--suite", "speeds", "--skills", "jump", "--trials", "1", "--quiet", "--out",
                               dir.path.string()}),
            "ok");
  std::ifstream in(dir.path / "skill-speeds.md");
  const std::string table((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(
      contains(table, "`set-inspector eval --suite speeds --skills jump --estimators truth --trials 1 --seed 1`"))
      << table;
  EXPECT_TRUE(contains(table, "| jump (truth) |")) << table;
  for (const char* row : {"| 0.00 m/s |", "| 0.75 m/s |", "| 1.50 m/s |"}) EXPECT_TRUE(contains(table, row)) << row;
  EXPECT_GT(std::filesystem::file_size(dir.path / "skill-speeds.png"), 1000u);
}

TEST(CliInputs, ANonFiniteValueInADatasetIsNamedByItsFileRowAndColumn) {
  test::TempDir dir;
  Dataset data = test::synthetic_dataset(3, 40, 1);
  data.obs[5 * data.obs_dim + 7] = std::nanf("");
  save_dataset(dir.path / "data", data);
  const std::string a = answer_of("train", {"--model", "mlp", "--data", (dir.path / "data").string(), "--out",
                                            (dir.path / "mlp.safetensors").string(), "--steps", "2", "--quiet"});
  EXPECT_TRUE(contains(a, "obs.npy: row 5, column 7 is not finite")) << a;
  EXPECT_FALSE(std::filesystem::exists(dir.path / "mlp.safetensors"));
}

TEST(Cli, ListFlagsRefuseEmptyItems) {
  EXPECT_EQ(split_list("set,kf", "--estimators"), (std::vector<std::string>{"set", "kf"}));
  EXPECT_THROW(split_list("set,,kf", "--estimators"), UsageError);
  EXPECT_THROW(split_list("", "--estimators"), UsageError);
}

}  // namespace
}  // namespace set::cli

namespace set::cli {
namespace {

// train --policy rl-walk: bad flags, configs and run folders are refused with a message, before
// any training.
TEST(CliInputs, TrainPolicyRefusesBadFlagsConfigsAndFolders) {
  test::TempDir dir;
  const std::string out = (dir.path / "run").string();
  EXPECT_TRUE(contains(answer_of("train", {"--policy", "rl-run", "--out", out}), "unknown --policy 'rl-run'"));
  EXPECT_TRUE(contains(answer_of("train", {"--policy", "rl-walk"}), "--out DIR is required"));
  EXPECT_TRUE(contains(answer_of("train", {"--policy", "rl-walk", "--model", "set", "--out", out}), "not both"));
  EXPECT_TRUE(contains(answer_of("train", {"--policy", "rl-walk", "--data", "x", "--out", out}), "--data has no effect"));
  EXPECT_TRUE(contains(
      answer_of("train", {"--model", "mlp", "--init-from", "r", "--data", "x", "--out", "w.safetensors"}),
      "--init-from has no effect without --policy"));
  EXPECT_TRUE(contains(answer_of("train", {"--policy", "rl-walk", "--out", out, "--iterations", "0"}), "--iterations"));
  EXPECT_TRUE(contains(answer_of("train", {"--policy", "rl-walk", "--out", out, "--threads", "x"}), "--threads"));
  EXPECT_TRUE(contains(answer_of("train", {"--policy", "rl-walk", "--out", out, "--observations", "eyes"}),
                       "unknown set 'eyes' (ground_true, blind, implicit)"));
  EXPECT_TRUE(contains(
      answer_of("train", {"--model", "mlp", "--observations", "blind", "--data", "x", "--out", "w.safetensors"}),
      "--observations has no effect without --policy"));
  EXPECT_TRUE(contains(answer_of("train", {"--policy", "rl-walk", "--out", out, "--resume", "--quiet"}),
                       "nothing to resume"));
  const std::string bad = (dir.path / "bad.json").string();
  std::ofstream(bad) << R"({"trainer": {}, "env": {}})";
  const std::string a = answer_of("train", {"--policy", "rl-walk", "--out", out, "--config", bad});
  EXPECT_TRUE(contains(a, "bad.json")) << a;
  const std::string missing = answer_of("train", {"--policy", "rl-walk", "--out", out, "--config", bad + ".no"});
  EXPECT_TRUE(contains(missing, "bad.json.no")) << missing;
  EXPECT_TRUE(contains(answer_of("train", {"--policy", "rl-walk", "--out", (dir.path / "a" / "b").string()}),
                       "does not exist"));
  EXPECT_FALSE(std::filesystem::exists(dir.path / "a"));
}

// --policy (serve, eval, record): unknown names, missing and broken files and suites without a
// learned policy are refused before anything runs; a policy file a run wrote drives eval.
TEST(CliInputs, ThePolicyFlagRefusesWhatItCannotLoadAndRunsALearnedPolicy) {
  test::TempDir dir;
  const std::string junk = (dir.path / "junk.safetensors").string();
  std::ofstream(junk) << "junk";
  const std::vector<std::string> loco = {"--suite", "locomotion", "--trials", "1", "--quiet"};
  auto with = [](std::vector<std::string> argv, const std::vector<std::string>& more) {
    argv.insert(argv.end(), more.begin(), more.end());
    return argv;
  };
  EXPECT_TRUE(contains(answer_of("eval", with(loco, {"--policy", "rl-run"})), "unknown policy 'rl-run'"));
  const std::string missing = answer_of("eval", with(loco, {"--policy", "rl-walk-nosuch"}));
  EXPECT_TRUE(contains(missing, "policy-rl-walk-nosuch.safetensors")) << missing;
  const std::string broken = answer_of("eval", with(loco, {"--policy", junk}));
  EXPECT_TRUE(contains(broken, "junk.safetensors")) << broken;
  EXPECT_TRUE(contains(answer_of("eval", {"--suite", "skills", "--policy", junk}), "--policy has no effect"));
  EXPECT_TRUE(contains(answer_of("serve", {"--policy", "rl-run"}), "unknown policy 'rl-run'"));
  EXPECT_TRUE(contains(answer_of("serve", {"--policy", junk}), "junk.safetensors"));
  const std::string rec =
      answer_of("record", {"--scenario", "walk", "--out", (dir.path / "v.mp4").string(), "--policy", junk});
  EXPECT_TRUE(contains(rec, "junk.safetensors")) << rec;
  EXPECT_FALSE(std::filesystem::exists(dir.path / "v.mp4"));

  // A policy a (tiny) PPO run wrote: eval drives the walk scenario with it; the jump scenario's
  // requests are refused up front (the learned policy has no skills).
  const std::string run = (dir.path / "run").string();
  ASSERT_EQ(answer_of("train", {"--policy", "rl-walk", "--out", run, "--iterations", "1", "--threads", "1", "--quiet"}),
            "ok");
  const std::string policy = run + "/policy.safetensors";
  EXPECT_EQ(answer_of("eval",
                      {"--scenario", "walk", "--estimators", "truth", "--trials", "1", "--quiet", "--policy", policy}),
            "ok");
  const std::string jump = answer_of(
      "eval", {"--scenario", "jump", "--estimators", "truth", "--trials", "1", "--quiet", "--policy", policy});
  EXPECT_TRUE(contains(jump, "jump")) << jump;
  EXPECT_NE(jump, "ok");

  // The paper's Implicit policy (the last 20 o, no o'): trained with --observations, its file
  // says so and drives the same scenario.
  const std::string implicit = (dir.path / "implicit").string();
  ASSERT_EQ(answer_of("train", {"--policy", "rl-walk", "--observations", "implicit", "--out", implicit, "--iterations",
                                "1", "--threads", "1", "--quiet"}),
            "ok");
  EXPECT_EQ(read_safetensors(implicit + "/policy.safetensors").meta("observations"), "implicit");
  const std::string resumed = answer_of("train", {"--policy", "rl-walk", "--out", implicit, "--resume", "--iterations",
                                                  "2", "--threads", "1", "--quiet"});
  EXPECT_TRUE(contains(resumed, "observations (the run's \"implicit\", now \"ground_true\")")) << resumed;
  EXPECT_EQ(answer_of("eval", {"--scenario", "walk", "--estimators", "truth", "--trials", "1", "--quiet", "--policy",
                               implicit + "/policy.safetensors"}),
            "ok");

  // collect rolls the learned policy out (the data its own estimators learn from) and says so.
  const std::string data = (dir.path / "data").string();
  ASSERT_EQ(answer_of("collect", {"--task", "walk", "--episodes", "1", "--seconds", "1", "--threads", "1", "--quiet",
                                  "--policy", policy, "--out", data}),
            "ok");
  std::ifstream meta(data + "/meta.json");
  EXPECT_EQ(nlohmann::json::parse(meta).at("policy"), policy);
  const std::string no_jump = answer_of(
      "collect", {"--task", "jump", "--episodes", "1", "--policy", policy, "--out", (dir.path / "jumps").string()});
  EXPECT_TRUE(contains(no_jump, "jump")) << no_jump;
  EXPECT_FALSE(std::filesystem::exists(dir.path / "jumps"));
}

}  // namespace
}  // namespace set::cli
