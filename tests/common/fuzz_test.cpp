// The fuzz harness reports what it is there to catch: a crash, a hang, an unclear error.
#include "tests/common/fuzz.h"

#include <gtest/gtest.h>

#include <csignal>
#include <stdexcept>

namespace set {
namespace {

TEST(FuzzHarness, ACrashAHangAndAnUnclearErrorAreReportedAndACleanRefusalIsNot) {
  const auto names_file = test::names("scenario.json");
  EXPECT_EQ(test::run_case([] {}, names_file), "");
  EXPECT_EQ(test::run_case([] { throw std::runtime_error("scenario.json: events[0].t: not a number"); }, names_file), "");
  EXPECT_EQ(test::run_case([] { throw std::runtime_error("bad"); }, names_file), "an unclear error (see stderr)");
  EXPECT_EQ(test::run_case([] { throw 3; }, names_file), "threw something that is not a std::exception");
  const std::string crash = test::run_case([] { std::raise(SIGSEGV); }, names_file);
  EXPECT_EQ(crash.rfind("crashed", 0), 0u) << crash;  // by the signal, or by ASan's report of it
  EXPECT_EQ(test::run_case(
                [] {
                  for (volatile unsigned i = 0;;) {  // unsigned: it wraps (an int would overflow, which
                    i = i + 1;                        // UBSan stops as a crash within about a second)
                  }
                },
                names_file, 1),
            "hung (over 1 s)");
}

TEST(FuzzHarness, MutationsAreTheSameForTheSameSeedAndChangeTheInput) {
  const std::string text = R"({"seed": 1, "events": [{"t": 1.0, "type": "jump"}]})";
  test::Mutator a(5), b(5);
  int changed = 0;
  for (int i = 0; i < 50; ++i) {
    const std::string x = a.bytes(text), y = b.bytes(text);
    EXPECT_EQ(x, y);
    changed += x != text;
    EXPECT_EQ(a.value(nlohmann::json::parse(text)), b.value(nlohmann::json::parse(text)));
  }
  EXPECT_GE(changed, 45);
}

}  // namespace
}  // namespace set
