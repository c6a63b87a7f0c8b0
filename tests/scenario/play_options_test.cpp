// The scenario player's options: without its checks it plays a scenario whose requests the caller
// checked itself (an estimator the episode lacks is then refused when due, not at construction),
// and the caller is told of each request applied, with what became of it, in order.
#include <gtest/gtest.h>

#include "common/paths.h"
#include "engine/robot/estimator_factory.h"
#include "engine/scenario/player.h"

namespace set {
namespace {

Scenario parse(const std::string& text) {
  return parse_scenario(nlohmann::json::parse(text), CommandRange{}, "scenario");
}

TEST(PlayOptions, UncheckedThePlayerRefusesWhatTheEpisodeLacksWhenItIsDue) {
  auto script = parse(R"({"seed": 3, "duration": 1,
    "events": [{"t": 0.1, "type": "command", "vx": 0.4}, {"t": 0.2, "type": "estimator", "name": "none"}]})");
  EngineConfig engine = load_engine_config(project_root());
  Episode episode(engine, policy_config_for(engine));
  add_estimators(episode, {"truth"}, project_root());
  EXPECT_THROW(ScenarioPlayer(episode, script, {"truth"}), ScenarioError);

  std::vector<std::pair<Request, Applied>> told;
  PlayOptions options;
  options.check = false;
  options.on_applied = [&](const Request& r, const Applied& a) { told.emplace_back(r, a); };
  ScenarioPlayer player(episode, script, {"truth"}, options);
  player.reset();
  player.advance_to(0.15);
  ASSERT_EQ(told.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<CommandRequest>(told[0].first));
  EXPECT_EQ(told[0].second.outcome, Outcome::Applied);
  EXPECT_EQ(told[0].second.text, player.last_event());
  player.advance_to(0.3);
  ASSERT_EQ(told.size(), 2u);
  EXPECT_TRUE(std::holds_alternative<EstimatorRequest>(told[1].first));
  EXPECT_EQ(told[1].second.outcome, Outcome::Refused) << told[1].second.text;
  EXPECT_EQ(player.refusals().size(), 1u);
  EXPECT_EQ(episode.driver(), 0);
}

}  // namespace
}  // namespace set
