// Fuzzing the POST bodies' readers: seeded mutations of the bodies the dashboard sends, as bytes
// and as JSON values, read as the routes read them, end in a 4xx refusal (HttpError, or the
// std::invalid_argument the route wrapper answers 400) and never in a crash, a hang or another
// exception (which the server would answer 500).
#include <gtest/gtest.h>

#include "engine/scenario/request.h"
#include "engine/scenario/scenario.h"
#include "tests/common/fuzz.h"
#include "web/json_body.h"

namespace set::web {
namespace {

std::string refusal_check(const std::exception& e) {
  if (auto* h = dynamic_cast<const HttpError*>(&e)) return h->status >= 400 && h->status < 500 ? "" : "HTTP status " + std::to_string(h->status);
  if (dynamic_cast<const std::invalid_argument*>(&e) || dynamic_cast<const ScenarioError*>(&e)) return "";
  return std::string("an answer 500: ") + e.what();
}

TEST(FuzzJsonBodies, MutatedBodiesAreRefusedAs4xxOrRead) {
  struct Route {
    std::string body;
    std::function<void(const std::string&)> read;
  };
  const std::vector<Route> routes = {
      {R"({"vx": 0.5, "vy": 0.0, "yaw_rate": 0.2})",
       [](const std::string& b) {
         JsonBody body(b, {"vx", "vy", "yaw_rate"});
         for (const char* f : {"vx", "vy", "yaw_rate"})
           if (body.has(f)) body.number(f, -10, 10, "m/s");
       }},
      {R"({"type": "backflip", "height": 0.4})",
       [](const std::string& b) {
         JsonBody body(b, {"type", "height"});
         body.string("type", {"jump", "backflip", "sideflip"});
         if (body.has("height")) body.number("height", Limits::kJumpHeightMin, Limits::kJumpHeightMax, "m");
       }},
      {R"({"dv": 1.5, "direction": "left", "duration": 0.1, "frame": "heading"})",
       [](const std::string& b) {
         JsonBody body(b, {"dv", "force", "direction", "duration", "frame"});
         nlohmann::json event = body.json();
         event["type"] = "push";
         request_from_json(event, {});
       }},
      {R"({"seed": 12})", [](const std::string& b) { JsonBody(b, {"seed"}).integer("seed", 0, 1LL << 53); }},
      {R"({"format": "set-inspector scenario 1", "seed": 3, "duration": 4, "events": [{"t": 1, "type": "command", "vx": 0.5}]})",
       [](const std::string& b) { parse_scenario(JsonBody(b, {"format", "seed", "duration", "events"}).json(), {}); }},
  };
  test::Mutator mutate(424242);
  int cases = 0;
  for (const auto& route : routes) {
    const nlohmann::json json = nlohmann::json::parse(route.body);
    for (int i = 0; i < test::fuzz_cases(200); ++i, ++cases) {
      const std::string body = i % 2 ? mutate.value(json).dump() : mutate.bytes(route.body);
      EXPECT_EQ(test::run_case([&] { route.read(body); }, refusal_check), "") << "body: " << body;
    }
  }
  EXPECT_EQ(cases, 5 * test::fuzz_cases(200));
}

}  // namespace
}  // namespace set::web
