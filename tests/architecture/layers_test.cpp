// The layer order of docs/architecture.md, read from the sources: every #include "..." in
// common/, estimator/, engine/, web/ and app/ must point to its own layer or one below it, and
// the live and lab layers never include each other. A failure names the file, the line and both
// layers.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "common/paths.h"
#include "tests/common/temp_dir.h"

namespace set {
namespace {

namespace fs = std::filesystem;

struct Layer {
  std::string name;
  int rank;  // may include layers of lower rank; live and lab share a rank and are not ordered
};

// The folder (relative to the root) a source path belongs to, longest prefix first.
std::optional<Layer> layer_of(const std::string& path) {
  static const std::vector<std::pair<std::string, Layer>> kFolders = {
      {"common/", {"common", 0}},       {"estimator/", {"estimator", 1}}, {"engine/robot/", {"robot", 2}},
      {"engine/policy/", {"robot", 2}}, {"engine/scenario/", {"scenario", 3}}, {"engine/live/", {"live", 4}},
      {"engine/lab/", {"lab", 4}},      {"web/", {"web", 5}},             {"app/", {"app", 6}}};
  for (const auto& [prefix, layer] : kFolders)
    if (path.rfind(prefix, 0) == 0) return layer;
  return std::nullopt;
}

// "FILE:LINE: includes "X" (layer A may not use layer B)" for each include against the order.
std::vector<std::string> layer_violations(const fs::path& root) {
  std::vector<std::string> found;
  const std::regex include_line(R"(^\s*#\s*include\s*"([^"]+)\")");
  for (const char* top : {"common", "estimator", "engine", "web", "app"}) {
    if (!fs::exists(root / top)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      const auto ext = entry.path().extension();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
      const std::string file = fs::relative(entry.path(), root).generic_string();
      const auto from = layer_of(file);
      std::ifstream in(entry.path());
      std::string line;
      for (int number = 1; std::getline(in, line); ++number) {
        std::smatch m;
        if (!std::regex_search(line, m, include_line)) continue;
        const std::string target = m[1];
        const auto to = layer_of(target);
        std::string why;
        if (!from)
          why = "the file is in no layer";
        else if (!to)
          why = "\"" + target + "\" is in no layer";
        else if (to->rank > from->rank || (to->rank == from->rank && to->name != from->name))
          why = "layer " + from->name + " may not use layer " + to->name;
        if (!why.empty())
          found.push_back(file + ":" + std::to_string(number) + ": includes \"" + target + "\" (" + why + ")");
      }
    }
  }
  return found;
}

void write_file(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

}  // namespace

TEST(Architecture, EveryIncludeFollowsTheLayerOrder) {
  const auto violations = layer_violations(project_root());
  for (const auto& v : violations) ADD_FAILURE() << v;
  EXPECT_TRUE(violations.empty());
}

TEST(Architecture, AnUpwardIncludeIsReportedWithItsFileAndLine) {
  const test::TempDir tree;
  const fs::path& root = tree.path;
  write_file(root / "engine/robot/sim.h", "#pragma once\n#include \"estimator/estimator.h\"\n");
  write_file(root / "engine/robot/episode.cpp",
             "#include \"engine/robot/sim.h\"\n\n#include \"engine/live/session/session.h\"\n");
  write_file(root / "engine/lab/collect/collector.cpp", "#include \"engine/live/render/renderer.h\"\n");
  write_file(root / "engine/live/session/session.h", "#pragma once\n#include \"engine/scenario/scenario.h\"\n");
  const auto violations = layer_violations(root);
  ASSERT_EQ(violations.size(), 2u);
  const std::string all = violations[0] + "\n" + violations[1];
  EXPECT_NE(all.find("engine/robot/episode.cpp:3: includes \"engine/live/session/session.h\" "
                     "(layer robot may not use layer live)"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("engine/lab/collect/collector.cpp:1: includes \"engine/live/render/renderer.h\" "
                     "(layer lab may not use layer live)"),
            std::string::npos)
      << all;
}

TEST(Architecture, PolicyIncludesNeitherMujocoNorTheSimulator) {
  // DESIGN.md: the policy never sees the truth, so it cannot include what reads mjData.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(project_root() / "engine/policy")) {
    std::ifstream in(entry.path());
    std::string line;
    ++files;
    for (int number = 1; std::getline(in, line); ++number) {
      EXPECT_EQ(line.find("mujoco"), std::string::npos) << entry.path() << ":" << number;
      EXPECT_EQ(line.find("mjData"), std::string::npos) << entry.path() << ":" << number;
      if (line.find("#include \"engine/robot/") != std::string::npos) {
        // Only the actuator model's types and the configs: not the sim, sensors or episode.
        EXPECT_TRUE(line.find("engine/robot/actuator.h") != std::string::npos ||
                    line.find("engine/robot/config.h") != std::string::npos)
            << entry.path() << ":" << number << ": " << line;
      }
    }
  }
  EXPECT_GT(files, 10);
}

TEST(Architecture, EstimatorAndCommonIncludeNoMujoco) {
  for (const char* top : {"estimator", "common"})
    for (const auto& entry : fs::recursive_directory_iterator(project_root() / top)) {
      if (!entry.is_regular_file()) continue;
      std::ifstream in(entry.path());
      std::string line;
      for (int number = 1; std::getline(in, line); ++number)
        EXPECT_EQ(line.find("#include <mujoco"), std::string::npos) << entry.path() << ":" << number;
    }
}

}  // namespace set
