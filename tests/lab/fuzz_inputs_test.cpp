// Fuzzing the scenario and config readers: seeded mutations of every shipped scenario and of the
// shipped configs, as bytes and as JSON values, never crash or hang a reader; every refusal names
// the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/paths.h"
#include "engine/lab/collect/collect_config.h"
#include "engine/lab/evaluation/paper_suite.h"
#include "engine/lab/evaluation/scenario_run.h"
#include "engine/lab/evaluation/trial_rules.h"
#include "engine/policy/flip_config.h"
#include "engine/policy/recover_config.h"
#include "engine/policy/running_jump_config.h"
#include "engine/robot/config.h"
#include "estimator/train/train_config.h"
#include "tests/common/fuzz.h"
#include "tests/common/temp_dir.h"

namespace set {
namespace {

namespace fs = std::filesystem;

// cases mutations of the file at `shipped` (half as bytes, half as JSON values) written to a file
// of the same name in a temporary folder, each read by reader(file).
void fuzz_json_file(const fs::path& shipped, int cases, uint64_t seed,
                    const std::function<void(const fs::path&)>& reader) {
  test::TempDir dir;
  const fs::path file = dir.path / shipped.filename();
  const std::string text = test::read_bytes(shipped);
  const nlohmann::json json = nlohmann::json::parse(text);
  test::Mutator mutate(seed);
  for (int i = 0; i < test::fuzz_cases(cases); ++i) {
    std::ofstream(file, std::ios::trunc) << (i % 2 ? mutate.value(json).dump() : mutate.bytes(text));
    EXPECT_EQ(test::run_case([&] { reader(file); }, test::names(file.filename().string())), "")
        << shipped.filename() << " case " << i << " of seed " << seed;
  }
}

TEST(FuzzInputs, MutatedScenariosAreRefusedNamingTheFileOrDrawValidTrials) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(project_root() / "configs" / "scenarios")) {
    fuzz_json_file(entry.path(), 200, 100 + files++, [](const fs::path& file) {
      const nlohmann::json scenario = read_scenario_json(file);
      for (int trial = 0; trial < 2; ++trial) trial_scenario(scenario, file.string(), CommandRange{}, 1, trial);
    });
  }
  EXPECT_GE(files, 6);
}

TEST(FuzzInputs, MutatedConfigsAreRefusedNamingTheFileAndKey) {
  const fs::path configs = project_root() / "configs";
  const std::vector<std::pair<fs::path, std::function<void(const fs::path&)>>> readers = {
      {configs / "robot.json", [](const fs::path& f) { load_robot_config(f); }},
      {configs / "sim.json", [](const fs::path& f) { load_sim_config(f); }},
      {configs / "randomization.json", [](const fs::path& f) { load_randomization_config(f); }},
      {configs / "collect.json", [](const fs::path& f) { load_collect_config(f); }},
      {configs / "evaluation" / "trials.json", [](const fs::path& f) { load_trial_rules(f); }},
      {configs / "evaluation" / "paper.json", [](const fs::path& f) { load_paper_config(f); }},
      {configs / "skills" / "backflip.json", [](const fs::path& f) { load_flip_config(f); }},
      {configs / "skills" / "jump.json", [](const fs::path& f) { load_jump_config(f); }},
      {configs / "skills" / "recover.json", [](const fs::path& f) { load_recover_config(f); }},
      {configs / "training" / "set.json", [](const fs::path& f) { read_train_config(f); }},
  };
  uint64_t seed = 500;
  for (const auto& [file, reader] : readers) fuzz_json_file(file, 100, seed++, reader);
}

}  // namespace
}  // namespace set
