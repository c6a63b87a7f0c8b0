#include "common/json_text.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace set {
namespace {

std::string nested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }

TEST(JsonText, ParsesNestingUpToTheLimit) {
  EXPECT_EQ(parse_json(std::string_view(nested(kMaxJsonDepth))).size(), 1u);
  std::istringstream in(R"({"a": [1, {"b": "[[[["}]})");
  EXPECT_EQ(parse_json(in)["a"][1]["b"], "[[[[");
}

TEST(JsonText, RefusesDeeperNestingAsAParseErrorWithoutExhaustingTheStack) {
  for (int depth : {kMaxJsonDepth + 1, 100000, 1000000}) {
    const std::string text = std::string(depth / 2, '[') + std::string(depth - depth / 2, '{');
    try {
      parse_json(std::string_view(nested(depth)));
      FAIL() << "depth " << depth << " was accepted";
    } catch (const nlohmann::json::parse_error& e) {
      EXPECT_NE(std::string(e.what()).find("nested deeper than 256 levels"), std::string::npos) << e.what();
    }
    std::istringstream in("{\"x\":" + text);
    EXPECT_THROW(parse_json(in), nlohmann::json::parse_error) << depth;
  }
}

}  // namespace
}  // namespace set
