// The policy config hash follows what the configs say, not how their comments read.
#include "common/provenance.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/common/temp_dir.h"

namespace set {
namespace {

void write(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

TEST(Provenance, ARewordedCommentChangesNoHashAValueDoes) {
  const test::TempDir root;
  write(root.path / "configs/policy/stand.json", R"({"_comment": "one", "h_walk": 0.25})");
  write(root.path / "configs/robot.json", R"({"torque_limit": 12.0, "gains": {"_comment": "inner", "kp": 60}})");
  const std::string before = policy_config_hash(root.path);
  const auto files_before = config_file_hashes(root.path);
  write(root.path / "configs/policy/stand.json", "{\n  \"_comment\": \"two, reworded\",\n  \"h_walk\": 0.25\n}\n");
  write(root.path / "configs/robot.json", R"({"gains": {"kp": 60, "_comment": "gone"}, "torque_limit": 12.0})");
  EXPECT_EQ(policy_config_hash(root.path), before);
  EXPECT_EQ(config_file_hashes(root.path), files_before);
  write(root.path / "configs/policy/stand.json", R"({"_comment": "two", "h_walk": 0.26})");
  EXPECT_NE(policy_config_hash(root.path), before);
  EXPECT_NE(config_file_hashes(root.path)["configs/policy/stand.json"], files_before["configs/policy/stand.json"]);
}

TEST(Provenance, AConfigThatIsNotJsonIsAnErrorNamingTheFile) {
  const test::TempDir root;
  write(root.path / "configs/robot.json", "{ not json");
  try {
    policy_config_hash(root.path);
    ADD_FAILURE() << "hashed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("robot.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace set
