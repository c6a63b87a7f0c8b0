#include "common/output_path.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tests/common/temp_dir.h"

namespace set {
namespace {

namespace fs = std::filesystem;

void expect_refused(void (*check)(const fs::path&), const fs::path& out, const std::string& why) {
  try {
    check(out);
    FAIL() << out << " was accepted";
  } catch (const OutputPathError& e) {
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(out.string()), std::string::npos) << e.what();
  }
}

TEST(OutputPath, AFileInAWritableFolderIsAcceptedAndNothingIsCreated) {
  test::TempDir dir;
  check_output_file(dir.path / "results.json");
  check_output_folder(dir.path / "report");
  check_output_folder(dir.path / "report/");
  check_output_folder(dir.path);
  EXPECT_TRUE(fs::is_empty(dir.path));
}

TEST(OutputPath, MissingParentsAndFoldersInPlaceOfFilesAreRefusedNamingThem) {
  test::TempDir dir;
  expect_refused(&check_output_file, dir.path / "missing" / "results.json", "does not exist");
  expect_refused(&check_output_file, dir.path, "is a folder");
  expect_refused(&check_output_file, "", "does not name a file");
  expect_refused(&check_output_folder, dir.path / "missing" / "report", "does not exist");
  std::ofstream(dir.path / "file") << "x";
  expect_refused(&check_output_folder, dir.path / "file", "not a folder");
}

}  // namespace
}  // namespace set
