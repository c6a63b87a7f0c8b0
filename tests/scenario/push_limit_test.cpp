// Pushes are limited by impulse as well as by force and duration: one push in the parser and the
// API, and all the pushes under way at once when one is applied.
#include <gtest/gtest.h>

#include <string>

#include "engine/scenario/apply.h"
#include "engine/scenario/request.h"
#include "tests/common/error_text.h"
#include "tests/robot/test_support.h"

namespace set {
namespace {

PushRequest force_push(double newtons, double seconds) {
  PushRequest p;
  p.kind = PushKind::Force;
  p.magnitude = newtons;
  p.duration = seconds;
  p.direction = {0, 0, 1};
  return p;
}

std::string refusal(const PushRequest& p) {
  return test::error_text<std::invalid_argument>([&] { validated_push(p, "events[3]."); }, "accepted");
}

TEST(PushLimits, AForcePushAboveTheImpulseLimitIsRefusedNamingTheField) {
  EXPECT_EQ(refusal(force_push(400, 1.0)), "events[3].force: force × duration = 400 N·s is above 60 N·s");
  EXPECT_EQ(refusal(force_push(250, 0.2)), "accepted") << "the shoves that knock the robot over stay allowed";
  EXPECT_EQ(refusal(force_push(60, 1.0)), "accepted");
  const nlohmann::json event = {{"t", 1.0}, {"type", "push"}, {"force", 400}, {"direction", "up"}, {"duration", 1.0}};
  EXPECT_THROW(request_from_json(event, CommandRange{}, "events[0]: "), std::invalid_argument);
}

TEST(PushLimits, PushesUnderWayAtOnceShareTheLimitWhenApplied) {
  const EngineConfig engine = test::nominal_config();
  Episode episode(engine, policy_config_for(engine));
  episode.add_builtin_estimator("truth");
  episode.reset(3);
  const Applied first = apply(episode, force_push(200, 0.2), {});  // 40 N·s
  EXPECT_EQ(first.outcome, Outcome::Applied);
  const Applied second = apply(episode, force_push(200, 0.2), {});  // 40 more, in the same tick window
  EXPECT_EQ(second.outcome, Outcome::Refused);
  EXPECT_NE(second.reason.find("above 60 N·s at once"), std::string::npos) << second.reason;
  EXPECT_NEAR(episode.sim().pending_push_impulse(), 40, 1e-9) << "the refused push was not added";
  while (episode.sim().time() < 0.25) episode.tick();
  EXPECT_NEAR(episode.sim().pending_push_impulse(), 0, 1e-9);
  EXPECT_EQ(apply(episode, force_push(200, 0.2), {}).outcome, Outcome::Applied) << "once the first is over";
}

}  // namespace
}  // namespace set
