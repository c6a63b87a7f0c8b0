#include "common/json_text.h"

#include <string>

namespace set {

namespace {

bool refuse_deep(int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
  if (depth >= kMaxJsonDepth)  // depth counts the levels open before this one
    throw nlohmann::json::parse_error::create(
        101, 0, "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels", nullptr);
  return true;
}

}  // namespace

nlohmann::json parse_json(std::istream& in) { return nlohmann::json::parse(in, refuse_deep); }

nlohmann::json parse_json(std::string_view text) { return nlohmann::json::parse(text, refuse_deep); }

}  // namespace set
