#pragma once
// JSON read from files and request bodies, its nesting bounded so that no input can exhaust the
// stack of a walk over it: deeper than kMaxJsonDepth levels is a parse error like any other
// (nlohmann::json::parse_error, "nested deeper than 256 levels").
#include <istream>
#include <nlohmann/json.hpp>
#include <string_view>

namespace set {

inline constexpr int kMaxJsonDepth = 256;

nlohmann::json parse_json(std::istream& in);
nlohmann::json parse_json(std::string_view text);

}  // namespace set
