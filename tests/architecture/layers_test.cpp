// The layer order of docs/architecture.md, read from the sources: every #include "..." in
// common/, estimator/, rl/, engine/, web/, app/ and python/ must point to its own layer or one below it, and
// the live and lab layers never include each other. A failure names the file, the line and both
// layers. Within a layer, the folders' includes form no cycle either.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <regex>
#include <set>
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
      {"common/", {"common", 0}},          {"estimator/", {"estimator", 1}}, {"rl/", {"rl", 2}},
      {"engine/policy/", {"policy", 3}},   {"engine/robot/", {"robot", 4}},  {"engine/scenario/", {"scenario", 5}},
      {"engine/live/", {"live", 6}},       {"engine/lab/", {"lab", 6}},      {"web/", {"web", 7}},
      {"app/", {"app", 8}},          {"python/", {"python", 8}}};
  for (const auto& [prefix, layer] : kFolders)
    if (path.rfind(prefix, 0) == 0) return layer;
  return std::nullopt;
}

struct Include {
  std::string file;  // relative to the root
  int line;
  std::string target;  // as written between the quotes
};

// Every #include "..." of the layers' sources, in file order.
std::vector<Include> project_includes(const fs::path& root) {
  std::vector<Include> found;
  const std::regex include_line(R"(^\s*#\s*include\s*"([^"]+)\")");
  for (const char* top : {"common", "estimator", "rl", "engine", "web", "app", "python"}) {
    if (!fs::exists(root / top)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      const auto ext = entry.path().extension();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
      const std::string file = fs::relative(entry.path(), root).generic_string();
      std::ifstream in(entry.path());
      std::string line;
      for (int number = 1; std::getline(in, line); ++number) {
        std::smatch m;
        if (std::regex_search(line, m, include_line)) found.push_back({file, number, m[1]});
      }
    }
  }
  return found;
}

// "FILE:LINE: includes "X" (layer A may not use layer B)" for each include against the order.
std::vector<std::string> layer_violations(const fs::path& root) {
  std::vector<std::string> found;
  for (const auto& [file, number, target] : project_includes(root)) {
    const auto from = layer_of(file);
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
  return found;
}

// The folders whose includes go round in a circle, each cycle as "A -> B -> ... -> A" with the
// first include of each step ("FILE:LINE"). A folder is a source file's directory.
std::vector<std::string> folder_cycles(const fs::path& root) {
  std::map<std::string, std::map<std::string, std::string>> edges;  // folder -> folder -> FILE:LINE
  for (const auto& [file, number, target] : project_includes(root)) {
    const std::string from = fs::path(file).parent_path().generic_string();
    const std::string to = fs::path(target).parent_path().generic_string();
    if (from != to && !edges[from].count(to)) edges[from][to] = file + ":" + std::to_string(number);
  }
  // Depth-first search; a back edge to a folder on the current path closes a cycle.
  std::vector<std::string> found, path;
  std::set<std::string> done, on_path;
  std::function<void(const std::string&)> visit = [&](const std::string& folder) {
    path.push_back(folder);
    on_path.insert(folder);
    for (const auto& [next, where] : edges[folder]) {
      if (on_path.count(next)) {
        std::string cycle;
        auto start = std::find(path.begin(), path.end(), next);
        for (auto it = start; it != path.end(); ++it) {
          const auto step = std::next(it) == path.end() ? next : *std::next(it);
          cycle += *it + " -> " + step + " (" + edges[*it][step] + ")" + (std::next(it) == path.end() ? "" : "; ");
        }
        found.push_back(cycle);
      } else if (!done.count(next)) {
        visit(next);
      }
    }
    on_path.erase(folder);
    path.pop_back();
    done.insert(folder);
  };
  for (const auto& [folder, _] : edges)
    if (!done.count(folder)) visit(folder);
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

TEST(Architecture, NoFoldersIncludeEachOtherInACircle) {
  const auto cycles = folder_cycles(project_root());
  for (const auto& c : cycles) ADD_FAILURE() << "folder cycle: " << c;
  EXPECT_TRUE(cycles.empty());
}

TEST(Architecture, AFolderCycleIsReportedWithTheIncludesThatCloseIt) {
  const test::TempDir tree;
  const fs::path& root = tree.path;
  write_file(root / "engine/lab/collect/collector.cpp", "#include \"engine/lab/evaluation/trials.h\"\n");
  write_file(root / "engine/lab/evaluation/trials.h", "#pragma once\n\n#include \"engine/lab/collect/parts.h\"\n");
  write_file(root / "engine/lab/collect/parts.h", "#pragma once\n");
  write_file(root / "engine/lab/tuning/cem.cpp", "#include \"engine/lab/collect/parts.h\"\n");
  const auto cycles = folder_cycles(root);
  ASSERT_EQ(cycles.size(), 1u);
  EXPECT_EQ(cycles[0],
            "engine/lab/collect -> engine/lab/evaluation (engine/lab/collect/collector.cpp:1); "
            "engine/lab/evaluation -> engine/lab/collect (engine/lab/evaluation/trials.h:3)");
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
  // The policy never sees the truth, so it cannot include what reads mjData.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(project_root() / "engine/policy")) {
    std::ifstream in(entry.path());
    std::string line;
    ++files;
    for (int number = 1; std::getline(in, line); ++number) {
      EXPECT_EQ(line.find("mujoco"), std::string::npos) << entry.path() << ":" << number;
      EXPECT_EQ(line.find("mjData"), std::string::npos) << entry.path() << ":" << number;
      // The policy is a layer below the robot: nothing of the sim, sensors or episode.
      EXPECT_EQ(line.find("#include \"engine/robot/"), std::string::npos) << entry.path() << ":" << number << ": " << line;
    }
  }
  EXPECT_GT(files, 10);
}

TEST(Architecture, EstimatorRlAndCommonIncludeNoMujoco) {
  for (const char* top : {"estimator", "rl", "common"})
    for (const auto& entry : fs::recursive_directory_iterator(project_root() / top)) {
      if (!entry.is_regular_file()) continue;
      std::ifstream in(entry.path());
      std::string line;
      for (int number = 1; std::getline(in, line); ++number)
        EXPECT_EQ(line.find("#include <mujoco"), std::string::npos) << entry.path() << ":" << number;
    }
}

}  // namespace set
