// DESIGN.md: "the policy never sees the truth" — engine/policy/ includes neither MuJoCo nor the
// simulator, so it cannot read mjData. This test reads the sources and fails on any such include.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/paths.h"

namespace set {

TEST(Architecture, PolicySourcesIncludeNeitherMujocoNorTheSimulator) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(project_root() / "engine/policy")) {
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    ++files;
    EXPECT_EQ(s.find("mujoco"), std::string::npos) << entry.path();
    EXPECT_EQ(s.find("engine/sim.h"), std::string::npos) << entry.path();
    EXPECT_EQ(s.find("mjData"), std::string::npos) << entry.path();
  }
  EXPECT_GT(files, 10);
}

TEST(Architecture, EstimatorSourcesDoNotIncludeMujoco) {
  for (const auto& entry : std::filesystem::recursive_directory_iterator(project_root() / "estimator")) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str().find("#include <mujoco"), std::string::npos) << entry.path();
  }
}

}  // namespace set
