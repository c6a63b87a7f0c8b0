// `set-inspector record` on the command line: help, a short run, and every bad argument giving a
// clear message, a non-zero exit status and no file.
#include "tests/live/video_support.h"

namespace set::video {
namespace {

using namespace set::video::test;

class RecordCli : public ::testing::Test {
 protected:
  void SetUp() override {
    binary_ = inspector_binary();
    ASSERT_TRUE(fs::exists(binary_)) << binary_ << " is not built (cmake --build builds it with the tests)";
    scenario_ = dir_.write("s.json", short_scenario(1.0));
  }
  ProcessResult record(const std::string& args) { return run(quoted(binary_.string()) + " record " + args); }
  std::string out() const { return quoted((dir_.path / "out.mp4").string()); }
  std::string scenario() const { return quoted(scenario_.string()); }

  TempDir dir_;
  fs::path binary_, scenario_;
};

TEST_F(RecordCli, HelpListsTheFlags) {
  ProcessResult r = record("--help");
  EXPECT_EQ(r.status, 0) << r.output;
  for (const char* flag : {"--scenario", "--estimator", "--out", "--seed", "--fps", "--size", "--camera"})
    EXPECT_NE(r.output.find(flag), std::string::npos) << flag;
}

TEST_F(RecordCli, RecordsAShortScenario) {
  ProcessResult r = record("--scenario " + scenario() + " --out " + out() + " --size 160x120 --fps 20 --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("20 frames"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("x real time"), std::string::npos) << r.output;
  nlohmann::json p = probe(dir_.path / "out.mp4");
  ASSERT_FALSE(p.contains("error")) << p.dump();
  EXPECT_EQ(std::stol(p["streams"][0]["nb_read_frames"].get<std::string>()), 20);
}

TEST_F(RecordCli, BadArgumentsFailClearlyAndLeaveNoFile) {
  const std::string s = " --scenario " + scenario();
  const fs::path bad_json = dir_.write("bad.json", R"({"seed": 1, "duration": -2})");
  const struct {
    std::string args, says;
  } cases[] = {
      {s + " --out " + out() + " --size 321x240", "even"},
      {s + " --out " + out() + " --size big", "--size"},
      {s + " --out " + quoted((dir_.path / "nowhere" / "x.mp4").string()), "does not exist"},
      {s + " --out " + out() + " --camera drone", "unknown camera"},
      {s + " --out " + out() + " --estimator oracle", "--estimator"},
      {s + " --out " + out() + " --estimator a,b,c", "at most two"},
      {s + " --out " + out() + " --fps 0", "--fps"},
      {" --scenario " + quoted(bad_json.string()) + " --out " + out(), "duration"},
      {" --scenario " + quoted((dir_.path / "missing.json").string()) + " --out " + out(), "cannot read scenario"},
      {s, "--out"},
      {s + " --out " + out() + " --bogus", "unknown flag"},
  };
  for (const auto& c : cases) {
    ProcessResult r = record(c.args + " --quiet");
    EXPECT_NE(r.status, 0) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(dir_.path / "out.mp4")) << c.args;
    EXPECT_EQ(dir_.entries().size(), 2u) << c.args << ": only the two scenario files";
  }
}

}  // namespace
}  // namespace set::video
