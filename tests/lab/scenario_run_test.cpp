// Scenario runs: every listed estimator scored in shadow on the driver's trajectory, skill windows,
// falls excluded, the same trials for every driver, deterministic per seed.
#include "engine/lab/evaluation/scenario_run.h"

#include <algorithm>
#include <cmath>

#include "engine/lab/evaluation/eval_results.h"
#include "estimator/io/safetensors.h"
#include "tests/lab/eval_support.h"

namespace set {
namespace {

using namespace set::eval_test;

TEST(ScenarioRun, TruthScoresZeroAndEveryEstimatorIsScoredOnEveryTick) {
  ScenarioRunSpec spec = spec_for("walk", {"truth", "none", "kf"}, "truth");
  auto scripts = trial_scenarios(spec);
  TrialLog log = run_scenario_trial(spec, scripts[0], 0);
  ASSERT_EQ(log.estimators.size(), 3u);
  EXPECT_FALSE(log.fell);
  const int64_t ticks = log.estimators[0].whole.ticks;
  EXPECT_NEAR(ticks, 12.0 * spec.engine.sim.estimator_hz, 2) << "one row per estimator tick of the 12 s scenario";
  for (const auto& e : log.estimators) EXPECT_EQ(e.whole.ticks, ticks) << e.name;
  for (double s : log.find("truth")->whole.sum) EXPECT_EQ(s, 0.0);
  const auto none = log.find("none")->whole.rmse(), kf = log.find("kf")->whole.rmse();
  EXPECT_GT(none[1], 0.2) << "none estimates v as the command: the trot is far from it at times";
  EXPECT_LT(kf[1], none[1]) << "the KF follows the velocity better than the command does";
  EXPECT_EQ(log.skill_requests, 0);
  EXPECT_EQ(log.estimators[0].window.ticks, 0) << "no skill, no window";
  EXPECT_GT(log.tracking_ticks, 100);
}

TEST(ScenarioRun, ADriverIsScoredInTheLoopAndTheRunIsDeterministic) {
  ScenarioRunSpec spec = spec_for("walk", {"truth", "kf"}, "kf");
  auto scripts = trial_scenarios(spec);
  TrialLog a = run_scenario_trial(spec, scripts[0], 0), b = run_scenario_trial(spec, scripts[0], 0);
  EXPECT_EQ(to_json(a), to_json(b));
  RunResult run = summarize_run({a}, "kf", "walk", spec.seed);
  EXPECT_EQ(run.rmse, run.shadow_rmse.at("kf")) << "the driver's in-loop RMSE is its own score on its run";
  spec.driver = "truth";
  TrialLog truth_driven = run_scenario_trial(spec, scripts[0], 0);
  EXPECT_NE(to_json(truth_driven)["estimators"], to_json(a)["estimators"]) << "another driver, another trajectory";
  EXPECT_EQ(truth_driven.seed, a.seed) << "but the same episode";
}

TEST(ScenarioRun, SkillWindowsRunFromTheRequestToTouchdownPlusHalfASecond) {
  ScenarioRunSpec spec = spec_for("jump", {"truth", "none"}, "truth");
  spec.teacher_forced = true;
  auto scripts = trial_scenarios(spec);
  Trace trace;
  TrialLog log = run_scenario_trial(spec, scripts[0], 0, &trace);
  EXPECT_EQ(log.skill_requests, 2);
  EXPECT_GE(log.skill_started, 1);
  // Each request's outcome, in request order: its verdict agrees with the counts, and a record
  // read back from JSON keeps it.
  ASSERT_EQ(log.skill_outcomes.size(), 2u);
  int successes = 0, started = 0;
  for (size_t i = 0; i < log.skill_outcomes.size(); ++i) {
    const SkillOutcome& o = log.skill_outcomes[i];
    const double scheduled = scripts[0].skill_requests()[i].first;
    if (scheduled >= 0)
      EXPECT_NEAR(o.requested_at, scheduled, 0.03);
    else  // timed after the previous landing: 1.5-2.5 s after it
      EXPECT_GT(o.requested_at, log.skill_outcomes[i - 1].requested_at + 1.5);
    EXPECT_EQ(o.skill, "jump");
    EXPECT_NE(std::find(std::begin(kSkillOutcomes), std::end(kSkillOutcomes), o.outcome), std::end(kSkillOutcomes))
        << o.outcome;
    successes += o.outcome == "success";
    started += o.outcome != "not started";
    EXPECT_EQ(o.rotation_deg, 0) << "a jump does not turn";
    if (o.outcome == "success") {
      EXPECT_LE(o.heading_deg, 20.0);
      EXPECT_GT(o.apex_m, spec.policy.stand.h_walk + 0.05) << "a jump flies";
      EXPECT_FALSE(o.trunk_contact) << "a jump lands on its feet";
    }
  }
  EXPECT_EQ(successes, log.skill_successes);
  EXPECT_EQ(started, log.skill_started);
  EXPECT_EQ(to_json(trial_log_from_json(to_json(log))), to_json(log));
  // The record keeps the trial's randomization draw, within the configured ranges.
  const RandomizationConfig& r = spec.engine.randomization;
  EXPECT_GE(log.domain.friction, r.friction[0]);
  EXPECT_LE(log.domain.friction, r.friction[1]);
  EXPECT_GE(log.domain.payload_mass, r.payload_mass[0]);
  EXPECT_LE(log.domain.payload_mass, r.payload_mass[1]);
  EXPECT_GE(log.domain.motor_strength, r.motor_strength[0]);
  EXPECT_LE(log.domain.motor_strength, r.motor_strength[1]);
  const auto& none = *log.find("none");
  EXPECT_GT(none.window.ticks, 25) << "at least one jump's window (0.5 s after touchdown alone is 25 ticks)";
  EXPECT_LT(none.window.ticks, none.whole.ticks / 2);
  int64_t in_window = 0;
  for (bool w : trace.in_window) in_window += w;
  EXPECT_EQ(in_window, none.window.ticks) << "the trace marks the same ticks";
  EXPECT_GT(none.window.rmse()[0], none.whole.rmse()[0]) << "h leaves h*_walk only around jumps";
  // The window opens at the first jump request.
  const double first_request = scripts[0].events[2].t;
  for (size_t i = 0; i < trace.time.size(); ++i)
    if (trace.in_window[i]) {
      EXPECT_NEAR(trace.time[i], first_request, 0.03);
      break;
    }
}

// The jump scenario's first trial (seed 3) with these events in place of its own, randomization off.
TrialLog jump_trial_with_events(const char* events) {
  ScenarioRunSpec spec = spec_for("jump", {"truth"}, "truth");
  spec.scenario["randomization"] = false;
  spec.scenario["events"] = nlohmann::json::parse(events);
  return run_scenario_trial(spec, trial_scenarios(spec)[0], 0);
}

// A skill is judged verdict_after_landing after its landing, or as the next skill starts when that
// comes first: a jump requested 1.6 s after the last one landed is in the air 2 s after that
// landing, and the first jump must not be judged "not in locomotion" for it.
TEST(ScenarioRun, ASkillIsJudgedAsTheNextStartsWhenThatComesBeforeItsVerdictTime) {
  const TrialLog log = jump_trial_with_events(R"([
    {"t": 1.5, "type": "command", "vx": 0.6},
    {"t": 2.5, "type": "command", "vx": 1.0},
    {"t": 4.0, "type": "jump", "skill": "jump", "height": 0.33},
    {"t": 6.05, "type": "jump", "skill": "jump", "height": 0.36},
    {"t": 8.5, "type": "command", "vx": 0.0}
  ])");
  ASSERT_EQ(log.skill_outcomes.size(), 2u);
  EXPECT_EQ(log.skill_outcomes[0].outcome, "success");
  EXPECT_EQ(log.skill_outcomes[1].outcome, "success");
  EXPECT_EQ(log.skill_successes, 2);
}

// The heading a skill must keep is the one the command turns to: a jump while turning at 1 rad/s
// is judged against the heading at the request plus the commanded turn since.
TEST(ScenarioRun, AHeadingIsJudgedAgainstTheTurnTheCommandAskedFor) {
  const TrialLog log = jump_trial_with_events(R"([
    {"t": 1.5, "type": "command", "vx": 0.6},
    {"t": 2.5, "type": "command", "vx": 0.8, "yaw_rate": 1.0},
    {"t": 4.0, "type": "jump", "skill": "jump", "height": 0.33},
    {"t": 8.5, "type": "command", "vx": 0.0}
  ])");
  ASSERT_EQ(log.skill_outcomes.size(), 1u);
  EXPECT_EQ(log.skill_outcomes[0].outcome, "success");
  EXPECT_LT(log.skill_outcomes[0].heading_deg, 20.0) << "the robot turned some 140° by the command meanwhile";
}

TEST(ScenarioRun, TicksAfterAFallAreLeftOutAndTheFallCounted) {
  ScenarioRunSpec spec = spec_for("reset", {"truth"}, "truth", 1);
  auto scripts = trial_scenarios(spec);
  TrialLog log = run_scenario_trial(spec, scripts[0], 0);
  ASSERT_TRUE(log.fell) << "the shove knocks the robot over";
  const double push_time = scripts[0].events[1].t;
  EXPECT_GT(log.fell_at, push_time);
  EXPECT_NEAR(log.estimators[0].whole.ticks, log.fell_at * spec.engine.sim.estimator_hz, 2)
      << "scored up to the fall only";
  EXPECT_GE(log.reset_triggers, 1);
  EXPECT_FALSE(log.missed_reset);
  RunResult run = summarize_run({log}, "truth", "reset", 3);
  EXPECT_EQ(run.falls, 1);
  ASSERT_TRUE(run.reset_success_rate.has_value());
  EXPECT_EQ(*run.reset_success_rate, log.stood_up ? 1.0 : 0.0);
}

TEST(ScenarioRun, ResultsAreTheSameForAnyThreadCount) {
  ScenarioRunSpec spec = spec_for("walk", {"truth", "none"}, "none", 2);
  auto one = run_scenario_trials(spec, 1), two = run_scenario_trials(spec, 2);
  ASSERT_EQ(one.size(), 2u);
  for (size_t i = 0; i < one.size(); ++i) EXPECT_EQ(to_json(one[i]), to_json(two[i]));
}

TEST(ScenarioRun, ADivergedSimulationFailsTheTrialWithItsReasonAndEndsIt) {
  ScenarioRunSpec spec = spec_for("walk", {"truth", "kf"}, "truth");
  spec.engine.sim.divergence_speed = 3.0;  // rad/s: the trot's first brisk swing counts as a blow-up
  auto scripts = trial_scenarios(spec);
  TrialLog log = run_scenario_trial(spec, scripts[0], 0);
  EXPECT_TRUE(log.diverged);
  EXPECT_FALSE(log.fell);
  EXPECT_NE(log.failure.find("the simulation diverged at "), std::string::npos) << log.failure;
  EXPECT_LT(log.estimators[0].whole.ticks, 6.0 * spec.engine.sim.estimator_hz) << "the trial ended at the divergence";
  const RunResult run = summarize_run({log}, "truth", "walk", spec.seed);
  EXPECT_EQ(run.successes, 0) << "a diverged trial is no success";
  EXPECT_EQ(run.diverged, 1);
  EXPECT_EQ(run.failures, 1);
  const TrialLog back = trial_log_from_json(to_json(log));
  EXPECT_EQ(back.diverged, log.diverged);
  EXPECT_EQ(back.failure, log.failure);
}

// A root whose set:walk weights load (finite, the right shapes) but overflow in the forward pass.
struct OverflowingWeightsRoot {
  TempDir dir;
  OverflowingWeightsRoot() {
    fs::create_directories(dir.path / "assets" / "weights");
    fs::create_directory_symlink(project_root() / "configs", dir.path / "configs");
    for (const char* f : {"cyberdog2.xml", "scene.xml"})
      fs::create_symlink(project_root() / "assets" / f, dir.path / "assets" / f);
    TensorFile shipped = read_safetensors(project_root() / "assets" / "weights" / "set-walk.safetensors");
    TensorFile scaled;
    scaled.metadata = shipped.metadata;
    for (const auto& t : shipped.tensors()) {
      std::vector<float> values(shipped.buffer().begin() + t.offset, shipped.buffer().begin() + t.offset + t.count);
      for (float& v : values) v *= 1e30f;
      scaled.add(t.name, t.shape, values.data());
    }
    write_safetensors(dir.path / "assets" / "weights" / "set-walk.safetensors", scaled);
  }
};

TEST(ScenarioRun, ANonFiniteEstimateFailsTheTrialItDrivesAndEndsItsScoresInShadow) {
  OverflowingWeightsRoot bad;
  ScenarioRunSpec spec = spec_for("walk", {"truth", "set:walk"}, "set:walk");
  spec.engine.root = bad.dir.path;
  auto scripts = trial_scenarios(spec);
  TrialLog driven = run_scenario_trial(spec, scripts[0], 0);
  EXPECT_NE(driven.failure.find("the driver set:walk gave a non-finite estimate at "), std::string::npos)
      << driven.failure;
  EXPECT_GE(driven.estimators[1].faulted_at, 0);
  EXPECT_LT(driven.estimators[0].whole.ticks, 2.0 * spec.engine.sim.estimator_hz) << "the trial ended at the fault";
  const RunResult driven_run = summarize_run({driven}, "set:walk", "walk", spec.seed);
  EXPECT_EQ(driven_run.successes, 0);
  EXPECT_EQ(driven_run.estimator_faults.at("set:walk"), 1);

  spec.driver = "truth";  // in shadow: the truth-driven trial runs on, set:walk scored up to its fault
  TrialLog shadow = run_scenario_trial(spec, scripts[0], 0);
  EXPECT_EQ(shadow.failure, "");
  EXPECT_NEAR(shadow.estimators[0].whole.ticks, 12.0 * spec.engine.sim.estimator_hz, 2);
  const EstimatorErrors& set = shadow.estimators[1];
  EXPECT_GE(set.faulted_at, 0);
  EXPECT_LT(set.whole.ticks, 2.0 * spec.engine.sim.estimator_hz);
  for (double sum : set.whole.sum) EXPECT_TRUE(std::isfinite(sum));
  const RunResult run = summarize_run({shadow}, "truth", "walk", spec.seed);
  EXPECT_EQ(run.successes, 1);
  EXPECT_EQ(run.estimator_faults.at("set:walk"), 1);
  EXPECT_EQ(run.estimator_faults.at("truth"), 0);
  EXPECT_EQ(trial_log_from_json(to_json(shadow)).estimators[1].faulted_at, set.faulted_at);
}

}  // namespace
}  // namespace set
