// A learned walking policy deployed: the policy file the PPO run writes read back
// (rl/actor_policy.h, engine/policy/learned_walk.h), the refusals of files that are not
// such a policy, and the FSM's Locomotion run by it (learned_locomotion.h): it acts at its own
// rate from o, the command and the driving estimate, exactly as the training env's interface says.
#include "engine/policy/learned_walk.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "common/paths.h"
#include "engine/lab/rl/walk_env.h"
#include "engine/lab/training/walk_train_run.h"
#include "engine/policy/policy.h"
#include "engine/policy/skill_table.h"
#include "engine/robot/episode.h"
#include "estimator/io/format_error.h"
#include "estimator/io/safetensors.h"
#include "tests/common/error_text.h"
#include "tests/common/temp_dir.h"
#include "tests/lab/rl_support.h"

namespace set {
namespace {

namespace fs = std::filesystem;

const EngineConfig& engine() { return test::shipped_engine(); }

RlWalkConfig tiny_config() {
  RlWalkConfig c = test::tiny_walk_run();
  c.trainer.actor_hidden = {16, 8};  // two hidden layers: the file's layer chain is read back
  c.trainer.init_std = 2.0;  // a large first update, so that the actor is far from its initial zeros
  return c;
}

// A trainer after two iterations (normalizer and actor no longer at their initial values), with
// its policy file written to file.
struct Trained {
  RlWalkConfig config = tiny_config();
  PpoTrainer trainer{config.trainer, [this](int) { return std::make_unique<WalkEnv>(engine(), config.env); }};
  explicit Trained(const fs::path& file) {
    trainer.run_iteration();
    trainer.run_iteration();
    write_walk_policy(trainer, config, file);
  }
};

std::vector<float> some_obs(int dim, int seed) {
  std::vector<float> x(dim);
  for (int i = 0; i < dim; ++i) x[i] = static_cast<float>(std::sin(0.7 * i + seed) * (1 + i % 5));
  return x;
}

TEST(ActorPolicy, ThePolicyFileActsAsTheTrainersDeterministicPolicy) {
  test::TempDir dir;
  Trained t(dir.path / "policy.safetensors");
  ActorPolicy actor = ActorPolicy::load(dir.path / "policy.safetensors");
  EXPECT_EQ(actor.obs_dim(), 63);
  EXPECT_EQ(actor.act_dim(), 12);
  EXPECT_EQ(actor.iteration(), 2);
  double largest = 0;
  for (int seed = 0; seed < 4; ++seed) {
    const std::vector<float> obs = some_obs(63, seed);
    std::vector<float> mine(12);
    actor.act(obs, mine);
    const RowMat<float>& want = t.trainer.deterministic_action(obs.data(), 1);
    for (int a = 0; a < 12; ++a) {
      EXPECT_NEAR(mine[a], want(0, a), 1e-6f * (1 + std::abs(want(0, a))));
      largest = std::max(largest, static_cast<double>(std::abs(want(0, a))));
    }
  }
  EXPECT_GT(largest, 1e-3) << "the actor acts (not all zeros): the comparison means something";
  std::vector<float> wrong(5), out(12);
  EXPECT_THROW(actor.act(wrong, out), std::invalid_argument);
}

std::string load_error(const fs::path& file) {
  return test::error_text<FormatError>([&] { load_learned_walk(file); }, "loaded");
}

TEST(ActorPolicy, RefusesFilesThatAreNotAPolicyOrDisagreeWithThemselves) {
  test::TempDir dir;
  const fs::path good = dir.path / "policy.safetensors";
  Trained t(good);
  EXPECT_EQ(load_error(good), "loaded");
  const TensorFile original = read_safetensors(good);
  auto variant = [&](const std::string& name, auto edit) {
    TensorFile f;
    for (const auto& v : original.tensors()) {
      std::vector<float> data(original.buffer().begin() + v.offset, original.buffer().begin() + v.offset + v.count);
      std::vector<int64_t> shape = v.shape;
      if (edit(v.name, shape, data)) f.add(v.name, shape, data.data());
    }
    f.metadata = original.metadata;
    const fs::path p = dir.path / name;
    write_safetensors(p, f);
    return p;
  };
  auto keep = [](const std::string&, std::vector<int64_t>&, std::vector<float>&) { return true; };

  EXPECT_NE(load_error(project_root() / "assets/weights/set-all.safetensors").find("not a policy file"),
            std::string::npos);
  const fs::path nan =
      variant("nan.safetensors", [](const std::string& n, std::vector<int64_t>&, std::vector<float>& d) {
        if (n == "actor.layers.1.weight") d[3] = std::nanf("");
        return true;
      });
  EXPECT_NE(load_error(nan).find("non-finite"), std::string::npos) << load_error(nan);
  const fs::path missing = variant(
      "missing.safetensors",
      [](const std::string& n, std::vector<int64_t>&, std::vector<float>&) { return n != "actor.layers.2.bias"; });
  EXPECT_NE(load_error(missing).find("actor.layers.2.bias"), std::string::npos) << load_error(missing);
  const fs::path shifted =
      variant("shifted.safetensors", [](const std::string& n, std::vector<int64_t>&, std::vector<float>& d) {
        if (n == "normalizer.mean") d[7] += 1.0f;
        return true;
      });
  EXPECT_NE(load_error(shifted).find("disagree"), std::string::npos) << load_error(shifted);

  const fs::path blind = variant("blind.safetensors", keep);  // a ground_true actor that says it is blind
  {
    TensorFile f = read_safetensors(blind);
    nlohmann::json c = nlohmann::json::parse(f.metadata["config"]);
    c["env"]["observations"] = "blind";
    f.metadata["config"] = c.dump();
    write_safetensors(blind, f);
  }
  EXPECT_NE(load_error(blind).find("interface gives 59"), std::string::npos) << load_error(blind);
  const fs::path bad_meta = variant("meta.safetensors", keep);
  {
    TensorFile f = read_safetensors(bad_meta);
    f.metadata["normalizer"] = "{not json";
    write_safetensors(bad_meta, f);
  }
  EXPECT_NE(load_error(bad_meta).find("'normalizer' is not JSON"), std::string::npos) << load_error(bad_meta);
  std::ofstream(dir.path / "junk.safetensors") << "junk";
  EXPECT_NE(load_error(dir.path / "junk.safetensors").find("junk.safetensors"), std::string::npos);
}

// The policy's view of a standing robot: o with the measured pose and a fixed estimate.
struct Inputs {
  Observation o;
  Privileged estimate;
  ImuExtension imu;
  Command command;
};

Inputs standing(const PolicyConfig& pc) {
  Inputs in;
  for (int k = 0; k < kNumJoints; ++k) in.o.values[Observation::kQ + k] = pc.stand_pose[k % 3];
  in.o.values[Observation::kGravity + 2] = -1;
  in.estimate = {0.25, 0.3, 0.0, 0.0};
  in.command.vx = 0.5;
  return in;
}

TEST(LearnedLocomotion, ActsAtItsOwnRateFromOTheCommandAndTheDrivingEstimate) {
  test::TempDir dir;
  Trained t(dir.path / "policy.safetensors");
  PolicyConfig pc = policy_config_for(engine());
  pc.learned_walk = load_learned_walk(dir.path / "policy.safetensors");
  Policy policy(pc);
  policy.set_dt(0.002);  // the FSM at 500 Hz, the learned policy at 50 Hz
  for (Skill s : all_skills()) {
    EXPECT_FALSE(policy.skill_available(s));
    EXPECT_NE(policy.request_skill(s, 0.4).find("learned walking policy has no skills"), std::string::npos);
  }
  Inputs in = standing(pc);
  const JointTargets first = policy.update(in.o, in.estimate, in.imu, in.command);
  EXPECT_EQ(policy.state(), StateId::Locomotion);

  // What the interface says the first tick gives: the actor on [o with the command, ô', 0 action].
  ActorPolicy actor = ActorPolicy::load(dir.path / "policy.safetensors");
  WalkPolicyInput input(pc.learned_walk->io);
  std::vector<float> x(63), a(12);
  input.write(in.o, {0.5, 0, 0}, in.estimate, x);
  actor.act(x, a);
  const JointTargets want = input.targets(a, uniform_pose(pc.stand_pose));
  for (int k = 0; k < kNumJoints; ++k) {
    EXPECT_DOUBLE_EQ(first.q[k], want.q[k]) << k;
    EXPECT_DOUBLE_EQ(first.kp[k], 40.0);
    EXPECT_DOUBLE_EQ(first.kd[k], 1.0);
  }
  // Held for the rest of its 20 ms (9 more FSM ticks) whatever the inputs do, then acting again.
  Inputs other = in;
  other.estimate.vx = -0.8;  // the driving estimate enters a ground_true policy's input
  for (int tick = 1; tick < 10; ++tick)
    EXPECT_EQ(policy.update(other.o, other.estimate, other.imu, other.command).q, first.q) << tick;
  const JointTargets next = policy.update(other.o, other.estimate, other.imu, other.command);
  EXPECT_NE(next.q, first.q) << "a new estimate, a new action at the 50 Hz tick";
  input.write(other.o, {0.5, 0, 0}, other.estimate, x);  // the second tick's input: the last action in it
  actor.act(x, a);
  EXPECT_EQ(next.q, input.targets(a, uniform_pose(pc.stand_pose)).q);
}

TEST(LearnedLocomotion, AnEpisodeRunsItAtTheSimsOwnPhysicsRate) {
  test::TempDir dir;
  Trained t(dir.path / "policy.safetensors");
  PolicyConfig pc = policy_config_for(engine());
  pc.learned_walk = load_learned_walk(dir.path / "policy.safetensors");
  Episode episode(engine(), pc);
  episode.add_builtin_estimator("truth");
  episode.set_driver(0);
  episode.reset(3);
  const double q0 = episode.sim().data()->qpos[7];
  for (int i = 0; i < 250; ++i) episode.tick();  // 0.5 s: policy ticks at 500 Hz, physics at 1 kHz
  EXPECT_EQ(episode.policy().state(), StateId::Locomotion);
  EXPECT_NE(episode.sim().data()->qpos[7], q0) << "the joints move under the learned policy's targets";
  EXPECT_TRUE(std::isfinite(episode.sim().truth().h));
}

}  // namespace
}  // namespace set
