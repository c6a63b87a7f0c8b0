#include <gtest/gtest.h>

#include <fstream>

#include "common/config_reader.h"
#include "engine/robot/config.h"
#include "tests/common/error_text.h"

namespace set {

namespace {
std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  auto path = std::filesystem::temp_directory_path() / ("set_config_test_" + name + ".json");
  std::ofstream(path) << text;
  return path;
}
const char* kRobot = R"({"model": "assets/scene.xml", "torque_limit": 12.0, "speed_full_torque": 11.52,
  "speed_zero_torque": 30.997, "stand_pose": [0, 0.8, -1.5], "default_kp": [60, 80, 60], "default_kd": [2.5, 2, 1.5]})";

std::string error_of(const std::filesystem::path& file) {
  return test::error_text<ConfigError>([&] { load_robot_config(file); }, "");
}
std::string with(const std::string& from, const std::string& to) {
  std::string s = kRobot;
  s.replace(s.find(from), from.size(), to);
  return s;
}
}  // namespace

TEST(Config, ShippedConfigsLoad) {
  EXPECT_NO_THROW(load_engine_config(SET_SOURCE_ROOT));
}

TEST(Config, ValidFileLoadsItsValues) {
  auto c = load_robot_config(write_temp("valid", with("12.0", "14.0")));
  EXPECT_EQ(c.torque_limit, 14.0);
  EXPECT_EQ(c.stand_pose[2], -1.5);
}

TEST(Config, MissingKeyNamesFileAndKey) {
  auto file = write_temp("missing", with(R"("torque_limit": 12.0,)", ""));
  auto msg = error_of(file);
  EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("\"torque_limit\": missing"), std::string::npos) << msg;
}

TEST(Config, WrongTypeNamesKeyAndExpectation) {
  auto msg = error_of(write_temp("type", with("12.0", "\"twelve\"")));
  EXPECT_NE(msg.find("torque_limit"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected a number"), std::string::npos) << msg;
}

TEST(Config, OutOfRangeValueNamesTheAllowedRange) {
  auto msg = error_of(write_temp("range", with("12.0", "1000")));
  EXPECT_NE(msg.find("outside [0.1, 100]"), std::string::npos) << msg;
  msg = error_of(write_temp("arraylen", with("[0, 0.8, -1.5]", "[0, 0.8]")));
  EXPECT_NE(msg.find("stand_pose"), std::string::npos) << msg;
}

TEST(Config, UnknownKeyIsAnError) {
  auto msg = error_of(write_temp("unknown", with("\"torque_limit\"", "\"torque_limt\": 1, \"torque_limit\"")));
  EXPECT_NE(msg.find("\"torque_limt\": unknown key"), std::string::npos) << msg;
}

TEST(Config, SyntaxErrorAndMissingFileNameTheFile) {
  auto file = write_temp("syntax", "{\"model\": ");
  EXPECT_NE(error_of(file).find(file.string() + ": not valid JSON"), std::string::npos);
  EXPECT_NE(error_of("/nonexistent/robot.json").find("cannot open"), std::string::npos);
}

TEST(Config, RatesMustDivide) {
  auto file = write_temp("rates", R"({"physics_hz": 1000, "policy_hz": 300, "estimator_hz": 50, "divergence_speed": 100})");
  try {
    load_sim_config(file);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("policy_hz"), std::string::npos);
  }
}

}  // namespace set
