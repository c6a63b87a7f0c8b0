// The PPO walking env (engine/lab/rl/walk_env.h) and its training run (walk_train_run.h): the
// observation layout per set, reward terms, termination on a fall, determinism, bit-identical
// env state and run resumes, and the refusals of bad configs and run folders.
#include "engine/lab/rl/walk_env.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "common/config_reader.h"
#include "common/paths.h"
#include "engine/lab/training/walk_train_run.h"
#include "estimator/io/safetensors.h"
#include "rl/ppo_checkpoint.h"
#include "tests/common/error_text.h"
#include "tests/common/temp_dir.h"
#include "tests/lab/rl_support.h"

namespace set {
namespace {

namespace fs = std::filesystem;

const EngineConfig& engine() { return test::shipped_engine(); }

WalkEnvConfig config_with(WalkObservations set) {
  WalkEnvConfig c = default_walk_env_config();
  c.io.observations = set;
  return c;
}

// A fixed, smooth action sequence (a trot-like wiggle) so rollouts exercise the physics.
std::vector<float> wiggle(int t) {
  std::vector<float> a(kNumJoints);
  for (int k = 0; k < kNumJoints; ++k) a[k] = 0.8f * static_cast<float>(std::sin(0.3 * t + k));
  return a;
}

struct Rollout {
  std::vector<float> obs, rewards;
  std::vector<int> ends;
};

Rollout roll(WalkEnv& env, int steps, int t0 = 0) {
  Rollout r;
  std::vector<float> obs(env.obs_dim());
  for (int t = 0; t < steps; ++t) {
    const auto a = wiggle(t0 + t);
    const StepOutcome out = env.step(a, obs);
    r.obs.insert(r.obs.end(), obs.begin(), obs.end());
    r.rewards.push_back(out.reward);
    r.ends.push_back(out.done * 2 + out.truncated);
  }
  return r;
}

TEST(WalkEnv, ObservationLayoutAndSizesPerSet) {
  EXPECT_EQ(config_with(WalkObservations::GroundTrue).obs_dim(), 47 + 4 + 12);
  EXPECT_EQ(config_with(WalkObservations::Blind).obs_dim(), 47 + 12);
  EXPECT_EQ(config_with(WalkObservations::Implicit).obs_dim(), 20 * 47 + 12);
  WalkEnvConfig no_action = config_with(WalkObservations::GroundTrue);
  no_action.io.last_action = false;
  EXPECT_EQ(no_action.obs_dim(), 51);

  WalkEnvConfig c = config_with(WalkObservations::GroundTrue);
  c.zero_probability = 0;
  WalkEnv env(engine(), c);
  EXPECT_EQ(env.act_dim(), 12);
  std::vector<float> obs(env.obs_dim());
  env.reset(3, obs);
  // cmd: the commanded velocities, no jump.
  EXPECT_FLOAT_EQ(obs[Observation::kCmd + 0], static_cast<float>(env.command()[0]));
  EXPECT_FLOAT_EQ(obs[Observation::kCmd + 1], static_cast<float>(env.command()[1]));
  EXPECT_FLOAT_EQ(obs[Observation::kCmd + 2], static_cast<float>(env.command()[2]));
  EXPECT_EQ(obs[Observation::kCmd + 3], 0.f);
  EXPECT_EQ(obs[Observation::kCmd + 4], 0.f);
  // o' right after o: the true trunk-CoM height at the stand pose; then the last action (none yet).
  EXPECT_NEAR(obs[47], env.sim().truth().h, 1e-6);
  EXPECT_NEAR(obs[47], 0.2465, 0.03);
  for (int k = 0; k < 12; ++k) EXPECT_EQ(obs[51 + k], 0.f);
  // The projected gravity points down at rest (noisy).
  EXPECT_NEAR(obs[Observation::kGravity + 2], -1.0, 0.1);
  std::vector<float> a(12, 0.5f);
  a[3] = 100.f;  // clamped to action_clip
  env.step(a, obs);
  EXPECT_FLOAT_EQ(obs[51 + 0], 0.5f);
  EXPECT_FLOAT_EQ(obs[51 + 3], static_cast<float>(c.io.action_clip));

  WalkEnv implicit(engine(), config_with(WalkObservations::Implicit));
  std::vector<float> io(implicit.obs_dim());
  implicit.reset(3, io);
  for (int i = 0; i < 47; ++i) EXPECT_EQ(io[i], io[19 * 47 + i]) << "the first o fills the history";
  implicit.step(wiggle(0), io);
  std::vector<float> before(io.begin() + 19 * 47, io.begin() + 20 * 47);
  implicit.step(wiggle(1), io);
  for (int i = 0; i < 47; ++i) EXPECT_EQ(io[18 * 47 + i], before[i]) << "the history shifts by one o";

  WalkEnv blind(engine(), config_with(WalkObservations::Blind));
  std::vector<float> bo(blind.obs_dim());
  blind.reset(3, bo);
  EXPECT_NEAR(bo[Observation::kGravity + 2], -1.0, 0.1);
}

TEST(WalkEnv, TrackingRewardIsOneAtPerfectTrackingAndTermsAreNamedInTheConfig) {
  const WalkEnvConfig c = default_walk_env_config();
  WalkStepInfo s;
  s.command = {0.8, -0.2, 0.5};
  s.lin_vel = {0.8, -0.2, 0.0};
  s.ang_vel = {0, 0, 0.5};
  EXPECT_DOUBLE_EQ(walk_reward_term("tracking_lin_vel", s, c), 1.0);
  EXPECT_DOUBLE_EQ(walk_reward_term("tracking_ang_vel", s, c), 1.0);
  s.lin_vel = {0.3, -0.2, 0.0};  // 0.5 m/s off: exp(-0.25 / 0.25)
  EXPECT_NEAR(walk_reward_term("tracking_lin_vel", s, c), std::exp(-1.0), 1e-12);
  s.lin_vel[2] = 0.3;
  EXPECT_NEAR(walk_reward_term("lin_vel_z", s, c), 0.09, 1e-12);
  // feet air time: a touchdown after 0.7 s in the air earns 0.7 - 0.25, only when asked to move.
  s.first_contact = {true, false, false, false};
  s.air_time_at_contact = {0.7, 0, 0, 0};
  EXPECT_NEAR(walk_reward_term("feet_air_time", s, c), 0.45, 1e-12);
  s.command = {0, 0, 0.5};
  EXPECT_EQ(walk_reward_term("feet_air_time", s, c), 0.0);
  EXPECT_THROW(walk_reward_term("no_such_term", s, c), std::invalid_argument);

  // Every term has a scale in the shipped config, and an unknown one is refused.
  const RlWalkConfig shipped = read_rl_walk_config(project_root() / "configs/training/rl_walk.json");
  EXPECT_EQ(shipped.env.io.observations, WalkObservations::GroundTrue);
  EXPECT_EQ(shipped.env.reward_scales.size(), walk_reward_names().size());
  nlohmann::json j = shipped.to_json();
  EXPECT_EQ(parse_rl_walk_config(j, "x").to_json(), j) << "to_json and parse agree";
  j["env"]["rewards"]["scales"]["stand_tall"] = 1.0;
  const std::string unknown_term = test::error_text<ConfigError>([&] { parse_rl_walk_config(j, "cfg.json"); },
                                                                 "an unknown reward term was accepted");
  EXPECT_NE(unknown_term.find("stand_tall"), std::string::npos) << unknown_term;
  EXPECT_NE(unknown_term.find("cfg.json"), std::string::npos) << unknown_term;
  j = shipped.to_json();
  j["env"]["policy_hz"] = 70;  // does not divide 200
  EXPECT_THROW(parse_rl_walk_config(j, "cfg.json"), ConfigError);
  j = shipped.to_json();
  j["env"]["observations"] = "oracle";
  EXPECT_THROW(parse_rl_walk_config(j, "cfg.json"), ConfigError);
}

TEST(WalkEnv, StandingStillWithZeroActionIsRewardedAndLimpLegsFall) {
  WalkEnvConfig c = default_walk_env_config();
  c.zero_probability = 1;  // stand still
  c.only_positive_rewards = false;
  WalkEnv env(engine(), c);
  std::vector<float> obs(env.obs_dim());
  env.reset(5, obs);
  const std::vector<float> zero(12, 0.f);
  double reward = 0;
  for (int t = 0; t < 50; ++t) {
    const StepOutcome out = env.step(zero, obs);
    ASSERT_FALSE(out.done) << "standing at the stand pose must not fall, step " << t;
    reward += out.reward;
  }
  EXPECT_GT(reward, 0.5 * 50 * c.policy_dt() * 1.5) << "tracking a zero command while standing";
  EXPECT_GT(env.sim().truth().h, 0.15);

  // No stiffness, no damping: the trunk sinks to the ground and the episode ends.
  c.io.kp = {0, 0, 0};
  c.io.kd = {0, 0, 0};
  WalkEnv limp(engine(), c);
  limp.reset(5, obs);
  bool done = false;
  for (int t = 0; t < 150 && !done; ++t) done = limp.step(zero, obs).done;
  EXPECT_TRUE(done) << "a limp robot falls";
  EXPECT_TRUE(limp.last_info().terminated);
}

TEST(WalkEnv, TheCommandCurriculumRisesAfterAWellTrackedFullEpisodeOnly) {
  WalkEnvConfig c = default_walk_env_config();
  c.episode_seconds = 0.2;
  c.zero_probability = 1;  // standing still at the stand pose tracks a zero command well
  WalkEnv env(engine(), c);
  std::vector<float> obs(env.obs_dim());
  env.reset(1, obs);
  EXPECT_DOUBLE_EQ(env.command_scale(), 0.3);
  const std::vector<float> zero(12, 0.f);
  StepOutcome out;
  for (int t = 0; t < 10; ++t) out = env.step(zero, obs);
  ASSERT_TRUE(out.truncated);
  env.reset(2, obs);
  EXPECT_NEAR(env.command_scale(), 0.4, 1e-12);
  for (int t = 0; t < 5; ++t) env.step(zero, obs);
  env.reset(3, obs);  // cut short: no rise
  EXPECT_NEAR(env.command_scale(), 0.4, 1e-12);
  c.curriculum = false;
  WalkEnv full(engine(), c);
  full.reset(1, obs);
  EXPECT_EQ(full.command_scale(), 1.0);
}

// An env saved after `before` steps and loaded into a fresh one: both roll on alike for `after`
// steps, in their observations and in the simulator's qpos and qvel, bit for bit.
void expect_resumes_alike(const WalkEnvConfig& c, uint64_t seed, int before, int after) {
  WalkEnv x(engine(), c), y(engine(), c);
  std::vector<float> ox(x.obs_dim());
  x.reset(seed, ox);
  roll(x, before);
  y.load_state(nlohmann::json::parse(x.save_state().dump()));
  EXPECT_EQ(roll(x, after, before).obs, roll(y, after, before).obs) << "seed " << seed << ", saved at " << before;
  const mjModel* m = x.sim().model();
  const mjData *dx = x.sim().data(), *dy = y.sim().data();
  EXPECT_EQ(std::vector<double>(dx->qpos, dx->qpos + m->nq), std::vector<double>(dy->qpos, dy->qpos + m->nq))
      << "seed " << seed << ", saved at " << before;
  EXPECT_EQ(std::vector<double>(dx->qvel, dx->qvel + m->nv), std::vector<double>(dy->qvel, dy->qvel + m->nv))
      << "seed " << seed << ", saved at " << before;
}

TEST(WalkEnv, TruncatesAtTheEpisodeLength) {
  WalkEnvConfig c = default_walk_env_config();
  c.episode_seconds = 0.2;  // 10 policy steps
  WalkEnv env(engine(), c);
  std::vector<float> obs(env.obs_dim());
  env.reset(1, obs);
  const Rollout r = roll(env, 10);
  for (int t = 0; t < 9; ++t) EXPECT_EQ(r.ends[t], 0) << t;
  EXPECT_TRUE(r.ends[9] == 1 || r.ends[9] == 2) << "the tenth step ends the episode";
}

TEST(WalkEnv, SameSeedSameRolloutAndSavedStateContinuesBitIdentically) {
  WalkEnvConfig c = default_walk_env_config();
  c.resample_seconds = {0.3, 0.5};  // commands change inside the rollout
  WalkEnv a(engine(), c), b(engine(), c);
  std::vector<float> oa(a.obs_dim()), ob(b.obs_dim());
  a.reset(11, oa);
  b.reset(11, ob);
  EXPECT_EQ(oa, ob);
  const Rollout ra = roll(a, 60), rb = roll(b, 60);
  EXPECT_EQ(ra.obs, rb.obs);
  EXPECT_EQ(ra.rewards, rb.rewards);
  WalkEnv other(engine(), c);
  other.reset(12, oa);
  EXPECT_NE(roll(other, 60).obs, ra.obs) << "another seed, another rollout";

  // Mid-episode state into a fresh env (JSON text round trip): both continue alike.
  const nlohmann::json state = nlohmann::json::parse(a.save_state().dump());
  WalkEnv c2(engine(), c);
  c2.load_state(state);
  const Rollout next_a = roll(a, 60, 60), next_c = roll(c2, 60, 60);
  EXPECT_EQ(next_a.obs, next_c.obs);
  EXPECT_EQ(next_a.rewards, next_c.rewards);
  EXPECT_EQ(next_a.ends, next_c.ends);

  // Bit for bit in the simulator's doubles too, from many save points (a restored qpos must not be
  // renormalized: that moves the free joint's quaternion by a bit).
  for (int k = 0; k < 12; ++k) expect_resumes_alike(c, 100 + k, 20 + 5 * k, 30);

  nlohmann::json bad = state;
  bad["sim"]["qpos"] = std::vector<double>(3, 0.0);
  EXPECT_THROW(c2.load_state(bad), std::runtime_error);
  bad = state;
  bad.erase("rng");
  EXPECT_THROW(c2.load_state(bad), std::runtime_error);
}

TEST(WalkEnv, PushesShoveTheTrunkLeaveTheCommandsAndSurviveASavedState) {
  WalkEnvConfig calm = default_walk_env_config();
  calm.resample_seconds = {0.3, 0.5};
  WalkEnvConfig pushed = calm;
  pushed.pushes = true;
  pushed.push_interval = {0.1, 0.3};  // the first push 5 to 15 policy steps in
  pushed.push_velocity = {1.0, 0.6};
  EXPECT_FALSE(calm.to_json().contains("pushes")) << "a run without pushes keeps its config as before";
  ASSERT_TRUE(pushed.to_json().contains("pushes"));
  {
    ConfigReader r(pushed.to_json(), "pushed.json");
    const WalkEnvConfig back = read_walk_env_config(r);
    EXPECT_EQ(back.to_json(), pushed.to_json());
    EXPECT_TRUE(back.pushes);
    nlohmann::json j = pushed.to_json();
    j["pushes"]["velocity"] = {1.0, -0.5};
    ConfigReader bad(j, "bad.json");
    EXPECT_THROW(read_walk_env_config(bad), ConfigError);
  }

  WalkEnv a(engine(), pushed), b(engine(), calm);
  std::vector<float> oa(a.obs_dim()), ob(b.obs_dim());
  a.reset(21, oa);
  b.reset(21, ob);
  int first = -1;
  double shove = 0;
  for (int t = 0; t < 40; ++t) {
    const auto act = wiggle(t);
    a.step(act, oa);
    b.step(act, ob);
    EXPECT_EQ(a.command(), b.command()) << "step " << t << ": pushes draw from their own stream";
    if (first < 0 && oa != ob) {
      first = t;
      const double* va = a.sim().data()->qvel;
      const double* vb = b.sim().data()->qvel;
      shove = std::hypot(va[0] - vb[0], va[1] - vb[1]);
    }
  }
  ASSERT_GE(first, 4) << "no push before 0.1 s";
  EXPECT_LE(first, 15) << "the first push by 0.3 s";
  EXPECT_GT(shove, 0.05) << "the push step changes the trunk's horizontal velocity";
  EXPECT_LT(shove, 3.0);

  // Saved and loaded at many points, pushes in between included: bit-identical.
  for (int k = 0; k < 6; ++k) expect_resumes_alike(pushed, 300 + k, 7 + 9 * k, 40);
}

TEST(WalkEnv, TheImplicitHistorySurvivesASavedState) {
  const WalkEnvConfig c = config_with(WalkObservations::Implicit);
  WalkEnv a(engine(), c), b(engine(), c);
  std::vector<float> obs(a.obs_dim());
  a.reset(4, obs);
  roll(a, 7);
  b.load_state(nlohmann::json::parse(a.save_state().dump()));
  EXPECT_EQ(roll(a, 5, 7).obs, roll(b, 5, 7).obs);
  nlohmann::json bad = a.save_state();
  bad["history"].erase(0);
  EXPECT_THROW(b.load_state(bad), std::runtime_error) << "a history of the wrong length";
}

RlWalkConfig tiny_run_config() {
  RlWalkConfig c = test::tiny_walk_run();
  c.env.episode_seconds = 0.2;  // episodes end (and restart) inside the run
  c.iterations = 2;
  return c;
}

// A tiny run into out, from scratch.
RlWalkRunOptions tiny_run(const fs::path& out) {
  RlWalkRunOptions o;
  o.engine = engine();
  o.config = tiny_run_config();
  o.out = out;
  return o;
}

std::vector<float> policy_weights(const fs::path& file) { return read_safetensors(file).buffer(); }

// The curve's rows without their last two columns (steps/s and wall time are not reproducible).
std::string reproducible_curve(const fs::path& file) {
  std::ifstream in(file);
  std::string out, line;
  while (std::getline(in, line)) {
    for (int cut = 0; cut < 2; ++cut) line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

TEST(WalkTrainRun, ResumeIsBitIdenticalAfterABreakOrAStopAndWritesPolicyAndCurve) {
  test::TempDir dir;
  RlWalkRunOptions o = tiny_run(dir.path / "straight");
  const RlWalkResult straight = run_rl_walk_training(o);
  EXPECT_EQ(straight.iterations, 2);
  EXPECT_EQ(straight.env_steps, 2 * 2 * 8);
  for (const char* f : {"checkpoint.safetensors", "policy.safetensors", "curve.csv", "curve.png", "run.json"})
    EXPECT_TRUE(fs::exists(o.out / f)) << f;
  const TrainingCurve curve = read_walk_curve(o.out / "curve.csv", "ground_true");
  ASSERT_EQ(curve.steps, (std::vector<double>{16, 32}));  // 2 envs x 8 steps per iteration
  EXPECT_EQ(curve.vx_rmse.size(), 2u);
  EXPECT_GT(curve.vx_rmse[0], 0.0);
  std::ofstream(dir.path / "other.csv") << "a,b\n1,2\n";
  EXPECT_THROW(read_walk_curve(dir.path / "other.csv", "x"), RlRunError);
  {
    std::ifstream in(o.out / "curve.csv");
    std::string header;
    std::getline(in, header);
    std::ofstream(dir.path / "bad.csv") << header << "\n1,oops\n";
  }
  try {
    read_walk_curve(dir.path / "bad.csv", "x");
    ADD_FAILURE() << "a bad row was read";
  } catch (const RlRunError& e) {
    EXPECT_NE(std::string(e.what()).find("row 2"), std::string::npos) << e.what();
  }

  const TensorFile policy = read_safetensors(o.out / "policy.safetensors");
  EXPECT_EQ(policy.meta("format"), "set-inspector-rl-policy");
  EXPECT_EQ(policy.meta("observations"), "ground_true");
  EXPECT_EQ(policy.meta("obs_dim"), "63");
  EXPECT_NO_THROW(nlohmann::json::parse(policy.meta("config")).at("env"));
  EXPECT_TRUE(policy.has("normalizer.mean") && policy.has("actor.log_std"));
  EXPECT_FALSE(policy.has("critic.layers.0.weight")) << "the deployable policy is the actor";

  RlWalkRunOptions half = o;
  half.out = dir.path / "resumed";
  half.config.iterations = 1;
  run_rl_walk_training(half);
  half.config.iterations = 2;
  half.resume = true;
  run_rl_walk_training(half);
  EXPECT_EQ(policy_weights(o.out / "policy.safetensors"), policy_weights(half.out / "policy.safetensors"));
  EXPECT_EQ(reproducible_curve(o.out / "curve.csv"), reproducible_curve(half.out / "curve.csv"));
  const TensorFile a = read_safetensors(o.out / "checkpoint.safetensors"),
                   b = read_safetensors(half.out / "checkpoint.safetensors");
  EXPECT_EQ(a.buffer(), b.buffer());
  EXPECT_EQ(a.metadata, b.metadata) << "every env's state, doubles included";

  // Stopped (a signal) after its first iteration of two: a checkpoint there, and resumed it is the
  // straight run.
  RlWalkRunOptions stopped = o;
  stopped.out = dir.path / "stopped";
  int asked = 0;
  stopped.stop = [&] { return ++asked == 1; };
  const RlWalkResult first = run_rl_walk_training(stopped);
  EXPECT_TRUE(first.stopped);
  EXPECT_EQ(first.iterations, 1);
  EXPECT_TRUE(first.last.checkpointed);
  EXPECT_EQ(read_walk_curve(stopped.out / "curve.csv", "x").steps.size(), 1u);
  stopped.resume = true;
  const RlWalkResult rest = run_rl_walk_training(stopped);
  EXPECT_FALSE(rest.stopped) << "the stop is not asked after the last iteration";
  EXPECT_EQ(rest.iterations, 2);
  EXPECT_EQ(read_safetensors(stopped.out / "checkpoint.safetensors").buffer(), a.buffer());
  EXPECT_EQ(reproducible_curve(o.out / "curve.csv"), reproducible_curve(stopped.out / "curve.csv"));
}

std::string refusal(const RlWalkRunOptions& o) {
  return test::error_text<RlRunError>([&] { run_rl_walk_training(o); }, "ran");
}

TEST(WalkTrainRun, AWarmStartBeginsFromAnotherRunsPolicyWithItsOwnConfig) {
  test::TempDir dir;
  RlWalkRunOptions source = tiny_run(dir.path / "source");
  run_rl_walk_training(source);

  RlWalkRunOptions tune = source;
  tune.out = dir.path / "tune";
  tune.config.env.pushes = true;  // another env config: a warm start may change it
  tune.config.env.push_interval = {0.05, 0.1};
  tune.config.iterations = 1;
  tune.init_from = source.out;  // the folder; its checkpoint is taken
  const RlWalkResult r = run_rl_walk_training(tune);
  EXPECT_EQ(r.iterations, 1) << "a new run counts its own iterations";
  std::ifstream in(tune.out / "run.json");
  const nlohmann::json run = nlohmann::json::parse(in);
  EXPECT_EQ(run.at("init_from").at("iteration"), 2);
  EXPECT_NE(run.at("init_from").at("checkpoint").get<std::string>().find("source"), std::string::npos);
  EXPECT_TRUE(run.at("config").at("env").contains("pushes"));
  EXPECT_NE(policy_weights(tune.out / "policy.safetensors"), policy_weights(source.out / "policy.safetensors"))
      << "it trained on from there";

  // Resumed, it keeps its record; --init-from with --resume, a missing source and a source with
  // other networks are refused.
  tune.config.iterations = 2;
  tune.resume = true;
  EXPECT_NE(refusal(tune).find("not both"), std::string::npos) << refusal(tune);
  tune.init_from.clear();
  run_rl_walk_training(tune);
  std::ifstream again(tune.out / "run.json");
  EXPECT_EQ(nlohmann::json::parse(again).at("init_from").at("iteration"), 2);

  RlWalkRunOptions bad = source;
  bad.out = dir.path / "bad";
  bad.init_from = dir.path / "nowhere";
  EXPECT_NE(refusal(bad).find("does not exist"), std::string::npos) << refusal(bad);
  bad.out = dir.path / "wide";
  bad.init_from = source.out;
  bad.config.trainer.actor_hidden = {24};
  EXPECT_NE(refusal(bad).find("actor_hidden"), std::string::npos) << refusal(bad);
}

TEST(WalkTrainRun, RefusesAFolderThatHoldsARunAMissingCheckpointAndAForeignOne) {
  test::TempDir dir;
  RlWalkRunOptions o = tiny_run(dir.path / "run");
  o.config.iterations = 1;
  o.resume = true;
  EXPECT_NE(refusal(o).find("nothing to resume"), std::string::npos) << refusal(o);
  o.resume = false;
  run_rl_walk_training(o);
  EXPECT_NE(refusal(o).find("already holds a run"), std::string::npos);
  o.resume = true;
  EXPECT_NE(refusal(o).find("nothing left to do"), std::string::npos);
  o.config.iterations = 2;
  o.config.trainer.ppo.loss.clip = 0.3;  // another run's config
  EXPECT_NE(refusal(o).find("cannot resume"), std::string::npos) << refusal(o);
  o.config.trainer.ppo.loss.clip = 0.2;
  o.config.env.io.action_scale = 0.5;
  EXPECT_NE(refusal(o).find("another env config: action_scale (the run's 0.25, now 0.5)"), std::string::npos)
      << refusal(o);
  o.config.env.io.action_scale = 0.25;
  std::ofstream(o.out / "checkpoint.safetensors") << "not a checkpoint";
  EXPECT_NE(refusal(o).find("cannot resume"), std::string::npos) << refusal(o);

  std::ofstream(o.out / "run.lock") << getppid() << "\n";  // a live process holds the folder
  EXPECT_NE(refusal(o).find("is in use by process"), std::string::npos) << refusal(o);
  fs::remove(o.out / "run.lock");

  RlWalkRunOptions nested = o;
  nested.resume = false;
  nested.out = dir.path / "no" / "such" / "run";
  EXPECT_NE(refusal(nested).find("does not exist"), std::string::npos) << refusal(nested);
  EXPECT_FALSE(fs::exists(dir.path / "no"));
}

}  // namespace
}  // namespace set
