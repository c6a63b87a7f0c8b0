// The live session's event log: the episode so far written as a scenario that always loads back,
// also when saved right after a reset, with every event replayed.
#include "engine/live/session/event_log.h"

#include <gtest/gtest.h>

namespace set::session {
namespace {

TEST(EventLog, WhatItWritesLoadsBackEvenWithNoTimePassed) {
  EventLog log;
  log.start(11, InitialPose::Stand, StateId::StandUp, true, "truth");
  Command c;
  c.vx = 0.2;
  log.record(0.0, CommandRequest{c, std::nullopt});
  const nlohmann::json written = log.to_json(0.0);  // saved at once: no sim time has passed
  EXPECT_GT(written["duration"].get<double>(), 0.0);
  const Scenario read = parse_scenario(written, CommandRange{}, "saved");
  EXPECT_EQ(read.seed, 11u);
  ASSERT_EQ(read.events.size(), 1u);
  EXPECT_EQ(std::get<CommandRequest>(read.events[0].request).command.vx, 0.2);
}

TEST(EventLog, TheDurationCoversTheLastEvent) {
  EventLog log;
  log.start(1, InitialPose::Stand, StateId::Locomotion, false, "truth");
  log.record(0.5, SkillRequest{Skill::Jump, 0.4});
  EXPECT_EQ(log.to_json(0.2)["duration"].get<double>(), 0.5);
  EXPECT_EQ(log.to_json(3.14159)["duration"].get<double>(), 3.142) << "to the millisecond";
}

}  // namespace
}  // namespace set::session
