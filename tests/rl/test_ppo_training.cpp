// PPO end to end on a toy point mass: it learns, a run is bit-identical for a seed whatever the
// thread count, a checkpointed and resumed run equals the uninterrupted one, and bad checkpoint
// files are clear errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>

#include "common/config_reader.h"
#include "estimator/io/format_error.h"
#include "estimator/io/safetensors.h"
#include "rl/ppo_checkpoint.h"
#include "rl/ppo_trainer.h"
#include "ppo_point_mass.h"
#include "tests/common/error_text.h"
#include "tests/common/temp_dir.h"

using namespace set;

namespace {

PpoTrainerConfig toy_config(int threads = 1) {
  PpoTrainerConfig c;
  c.actor_hidden = {32, 32};
  c.critic_hidden = {32, 32};
  c.num_envs = 16;
  c.threads = threads;
  c.seed = 5;
  return c;
}

std::unique_ptr<Environment> make_point_mass(int) { return std::make_unique<test::PointMassEnv>(); }

// Everything reproducible about an iteration (not the wall-clock steps/s).
void expect_same_stats(const IterationStats& a, const IterationStats& b, int i) {
  EXPECT_EQ(a.iteration, b.iteration) << i;
  EXPECT_EQ(a.env_steps, b.env_steps) << i;
  EXPECT_EQ(a.mean_episode_return, b.mean_episode_return) << i;
  EXPECT_EQ(a.mean_episode_length, b.mean_episode_length) << i;
  EXPECT_EQ(a.episodes_in_window, b.episodes_in_window) << i;
  EXPECT_EQ(a.episodes_finished, b.episodes_finished) << i;
  EXPECT_EQ(a.mean_reward, b.mean_reward) << i;
  EXPECT_EQ(a.action_std, b.action_std) << i;
  EXPECT_EQ(a.ppo.kl, b.ppo.kl) << i;
  EXPECT_EQ(a.ppo.surrogate, b.ppo.surrogate) << i;
  EXPECT_EQ(a.ppo.value_loss, b.ppo.value_loss) << i;
  EXPECT_EQ(a.ppo.entropy, b.ppo.entropy) << i;
  EXPECT_EQ(a.ppo.clip_fraction, b.ppo.clip_fraction) << i;
  EXPECT_EQ(a.ppo.grad_norm, b.ppo.grad_norm) << i;
  EXPECT_EQ(a.ppo.learning_rate, b.ppo.learning_rate) << i;
}

void expect_same_trainer(PpoTrainer& a, PpoTrainer& b) {
  EXPECT_EQ(a.iteration(), b.iteration());
  EXPECT_TRUE(a.model().params() == b.model().params()) << "model parameters differ";
  EXPECT_EQ(a.ppo().optimizer().first_moment(), b.ppo().optimizer().first_moment());
  EXPECT_EQ(a.ppo().optimizer().second_moment(), b.ppo().optimizer().second_moment());
  EXPECT_EQ(a.ppo().optimizer().steps_taken(), b.ppo().optimizer().steps_taken());
  EXPECT_EQ(a.ppo().learning_rate(), b.ppo().learning_rate());
  EXPECT_EQ(a.normalizer().to_json(), b.normalizer().to_json());
  for (int e = 0; e < a.config().num_envs; ++e) EXPECT_EQ(a.env(e).save_state(), b.env(e).save_state()) << e;
}

}  // namespace

TEST(PpoTrainer, LearnsToReachAndHoldTheTarget) {
  PpoTrainer trainer(toy_config(), make_point_mass);
  std::vector<IterationStats> stats = trainer.train(60, std::getenv("PPO_TEST_LOG") ? &std::cout : nullptr);
  // Per-step reward of the first iteration (the initial, random policy) against the last: an
  // episode is 40 steps, so the mean return over the window follows the same ratio.
  const double first = stats.front().mean_reward, last = stats.back().mean_reward;
  EXPECT_GT(last, first + 0.25) << format_iteration_stats(stats.front()) << "\n"
                                << format_iteration_stats(stats.back());
  EXPECT_GT(stats.back().mean_episode_return, 0.7 * test::PointMassEnv::kEpisodeSteps)
      << format_iteration_stats(stats.back());
  // The deployed policy (mean action) holds the target from a fresh episode.
  test::PointMassEnv env;
  std::vector<float> obs(3);
  env.reset(12345, obs);
  double reward = 0;
  for (int t = 0; t < test::PointMassEnv::kEpisodeSteps; ++t) {
    const RowMat<float>& a = trainer.deterministic_action(obs.data(), 1);
    reward += env.step(std::span<const float>(a.data(), 1), obs).reward;
  }
  EXPECT_GT(reward, 0.6 * test::PointMassEnv::kEpisodeSteps);
}

TEST(PpoTrainer, LearnsWithAdvantagesNormalizedOverTheWholeBatch) {
  PpoTrainerConfig c = toy_config();
  c.ppo.advantage_normalization = "batch";
  PpoTrainer trainer(c, make_point_mass);
  std::vector<IterationStats> stats = trainer.train(60);
  EXPECT_GT(stats.back().mean_reward, stats.front().mean_reward + 0.25) << format_iteration_stats(stats.front()) << "\n"
                                                                        << format_iteration_stats(stats.back());
}

TEST(PpoTrainerConfig, JsonRoundTripsAndErrorsNameTheKey) {
  PpoTrainerConfig c = toy_config(2);
  c.ppo.epochs = 2;
  const PpoTrainerConfig back = parse_ppo_trainer_config(c.to_json(), "train.json");
  EXPECT_EQ(back.to_json(), c.to_json());
  nlohmann::json j = c.to_json();
  j["actor_hidden"] = {64, 0.5};
  std::string e = test::error_text<ConfigError>([&] { parse_ppo_trainer_config(j, "train.json"); },
                                                "a layer width of 0.5 was accepted");
  EXPECT_NE(e.find("train.json"), std::string::npos) << e;
  EXPECT_NE(e.find("actor_hidden"), std::string::npos) << e;
  j = c.to_json();
  j["ppo"]["gamma"] = 1.5;
  e = test::error_text<ConfigError>([&] { parse_ppo_trainer_config(j, "train.json"); }, "gamma 1.5 was accepted");
  EXPECT_NE(e.find("ppo.gamma"), std::string::npos) << e;
}

TEST(PpoTrainer, AdaptiveLearningRateFollowsTheKl) {
  // A desired KL far below any step's KL drives the rate to its floor; far above, to its ceiling.
  for (double desired_kl : {1e-6, 10.0}) {
    PpoTrainerConfig c = toy_config();
    c.ppo.desired_kl = desired_kl;
    PpoTrainer trainer(c, make_point_mass);
    IterationStats s = trainer.train(3).back();
    if (desired_kl < 1e-3)
      EXPECT_EQ(s.ppo.learning_rate, c.ppo.min_learning_rate);
    else
      EXPECT_EQ(s.ppo.learning_rate, c.ppo.max_learning_rate);
  }
}

TEST(PpoTrainer, RunIsBitIdenticalForASeedWhateverTheThreadCount) {
  PpoTrainer one(toy_config(1), make_point_mass), two(toy_config(2), make_point_mass);
  std::vector<IterationStats> a = one.train(4), b = two.train(4);
  for (int i = 0; i < 4; ++i) expect_same_stats(a[i], b[i], i);
  expect_same_trainer(one, two);
  PpoTrainerConfig other = toy_config(1);
  other.seed = 6;
  PpoTrainer different(other, make_point_mass);
  different.train(1);
  EXPECT_FALSE(different.model().params() == one.model().params());
}

TEST(PpoCheckpoint, ResumedRunIsBitIdenticalToTheUninterruptedOne) {
  const int K = 6;
  for (int threads : {1, 2}) {
    test::TempDir dir;
    PpoTrainer whole(toy_config(threads), make_point_mass);
    std::vector<IterationStats> expected = whole.train(K);

    std::vector<IterationStats> resumed;
    {
      PpoTrainer first_half(toy_config(threads), make_point_mass);
      resumed = first_half.train(K / 2);
      save_ppo_checkpoint(first_half, dir.path / "ppo.safetensors");
    }
    PpoTrainer second_half(toy_config(threads), make_point_mass);
    load_ppo_checkpoint(second_half, dir.path / "ppo.safetensors");
    EXPECT_EQ(second_half.iteration(), K / 2);
    for (const IterationStats& s : second_half.train(K - K / 2)) resumed.push_back(s);
    for (int i = 0; i < K; ++i) expect_same_stats(expected[i], resumed[i], i);
    expect_same_trainer(whole, second_half);
  }
}

namespace {

std::string load_error(const std::filesystem::path& file) {
  PpoTrainer trainer(toy_config(), make_point_mass);
  return test::error_text<FormatError>([&] { load_ppo_checkpoint(trainer, file); }, "");
}

// What loading tensors written to file says.
std::string load_error(const TensorFile& tensors, const std::filesystem::path& file) {
  write_safetensors(file, tensors);
  return load_error(file);
}

// A toy run trained for `iterations` and checkpointed to file.
std::unique_ptr<PpoTrainer> checkpointed_run(const std::filesystem::path& file, int iterations) {
  auto trainer = std::make_unique<PpoTrainer>(toy_config(), make_point_mass);
  trainer->train(iterations);
  save_ppo_checkpoint(*trainer, file);
  return trainer;
}

}  // namespace

TEST(PpoCheckpoint, BadFilesAreClearErrorsNamingTheFile) {
  test::TempDir dir;
  const std::filesystem::path good = dir.path / "good.safetensors";
  checkpointed_run(good, 1);
  const std::string bytes = test::read_bytes(good);

  // Missing.
  std::string m = load_error(dir.path / "missing.safetensors");
  EXPECT_NE(m.find("missing.safetensors"), std::string::npos) << m;

  // Truncated at several places.
  for (size_t keep : {size_t{0}, size_t{5}, size_t{100}, bytes.size() / 2, bytes.size() - 1}) {
    const auto file = dir.path / "truncated.safetensors";
    test::write_bytes(file, bytes.substr(0, keep));
    m = load_error(file);
    EXPECT_NE(m.find("truncated.safetensors"), std::string::npos) << "kept " << keep << ": " << m;
  }

  // Not a checkpoint: a safetensors file without the format, and one of another format.
  TensorFile plain;
  const float x[2] = {1, 2};
  plain.add("weight", {2}, x);
  m = load_error(plain, dir.path / "plain.safetensors");
  EXPECT_NE(m.find("plain.safetensors"), std::string::npos) << m;
  EXPECT_NE(m.find("not a PPO checkpoint"), std::string::npos) << m;
  plain.metadata["format"] = "set-inspector";
  EXPECT_NE(load_error(plain, dir.path / "model.safetensors").find("not a PPO checkpoint"), std::string::npos);

  // A tensor of the wrong shape, and a missing one.
  TensorFile f = read_safetensors(good);
  TensorFile reshaped, dropped;
  reshaped.metadata = dropped.metadata = f.metadata;
  for (const TensorView& v : f.tensors()) {
    const float* data = f.buffer().data() + v.offset;
    if (v.name == "actor.log_std") {
      const float wide[2] = {data[0], data[0]};
      reshaped.add(v.name, {2}, wide);
    } else {
      reshaped.add(v.name, v.shape, data);
    }
    if (v.name != "optimizer.exp_avg") dropped.add(v.name, v.shape, data);
  }
  m = load_error(reshaped, dir.path / "reshaped.safetensors");
  EXPECT_NE(m.find("reshaped.safetensors"), std::string::npos) << m;
  EXPECT_NE(m.find("actor.log_std"), std::string::npos) << m;
  m = load_error(dropped, dir.path / "dropped.safetensors");
  EXPECT_NE(m.find("optimizer.exp_avg"), std::string::npos) << m;

  // Broken state JSON, and a checkpoint of another configuration.
  TensorFile broken = f;
  broken.metadata["state"] = "{\"iteration\": ";
  m = load_error(broken, dir.path / "broken.safetensors");
  EXPECT_NE(m.find("broken.safetensors"), std::string::npos) << m;
  EXPECT_NE(m.find("state"), std::string::npos) << m;
  broken.metadata["state"] = "{\"iteration\": 1}";
  EXPECT_NE(load_error(broken, dir.path / "partial.safetensors").find("partial.safetensors"), std::string::npos);

  PpoTrainerConfig other = toy_config();
  other.num_envs = 8;
  PpoTrainer trainer(other, make_point_mass);
  m = test::error_text<FormatError>([&] { load_ppo_checkpoint(trainer, good); },
                                    "a checkpoint of 16 envs loaded into a trainer of 8");
  EXPECT_NE(m.find("num_envs"), std::string::npos) << m;
}

TEST(PpoCheckpoint, AWarmStartTakesTheModelAndNormalizerAndNothingElse) {
  test::TempDir dir;
  const std::filesystem::path file = dir.path / "source.safetensors";
  const auto source = checkpointed_run(file, 3);

  // Another run: more envs, another seed and learning rate; the same networks.
  PpoTrainerConfig config = toy_config();
  config.num_envs = 8;
  config.seed = 99;
  config.ppo.learning_rate = 1e-4;
  PpoTrainer warm(config, make_point_mass), cold(config, make_point_mass);
  EXPECT_EQ(warm_start_from_ppo_checkpoint(warm, file), 3) << "the source's iteration";
  EXPECT_EQ(warm.model().params(), source->model().params());
  EXPECT_EQ(warm.normalizer().to_json(), source->normalizer().to_json());
  EXPECT_EQ(warm.iteration(), 0) << "a new run's counters";
  EXPECT_EQ(warm.ppo().optimizer().steps_taken(), 0) << "a fresh optimizer";
  const float obs[3] = {0.3f, -0.2f, 0.1f};
  const RowMat<float> a = source->deterministic_action(obs, 1), b = warm.deterministic_action(obs, 1);
  EXPECT_EQ(a(0, 0), b(0, 0)) << "the source's policy, as deployed";
  EXPECT_NE(cold.deterministic_action(obs, 1)(0, 0), a(0, 0));
  // The rollouts are the new run's own: its envs, its seed, its schedule.
  const IterationStats s = warm.train(1).back();
  EXPECT_EQ(s.env_steps, 8LL * config.ppo.steps_per_env);

  // Other networks are refused, naming what differs; the trainer is left as it was.
  PpoTrainerConfig wider = toy_config();
  wider.actor_hidden = {64, 32};
  PpoTrainer other(wider, make_point_mass);
  const std::vector<float> before = other.model().params();
  const std::string other_networks = test::error_text<FormatError>([&] { warm_start_from_ppo_checkpoint(other, file); },
                                                                   "a 32-32 actor loaded into a 64-32 one");
  EXPECT_NE(other_networks.find("actor_hidden"), std::string::npos) << other_networks;
  EXPECT_NE(other_networks.find("source.safetensors"), std::string::npos) << other_networks;
  EXPECT_EQ(other.model().params(), before);
  // A file that is not a checkpoint, and one with a non-finite weight.
  TensorFile plain;
  const float x[2] = {1, 2};
  plain.add("weight", {2}, x);
  write_safetensors(dir.path / "plain.safetensors", plain);
  EXPECT_THROW(warm_start_from_ppo_checkpoint(cold, dir.path / "plain.safetensors"), FormatError);
  TensorFile f = read_safetensors(file), poisoned;
  poisoned.metadata = f.metadata;
  for (const TensorView& v : f.tensors()) {
    std::vector<float> data(f.buffer().begin() + static_cast<std::ptrdiff_t>(v.offset),
                            f.buffer().begin() + static_cast<std::ptrdiff_t>(v.offset + v.count));
    if (v.name == "critic.layers.0.bias") data[0] = std::nanf("");
    poisoned.add(v.name, v.shape, data.data());
  }
  write_safetensors(dir.path / "nan.safetensors", poisoned);
  const std::string nan = test::error_text<FormatError>(
      [&] { warm_start_from_ppo_checkpoint(cold, dir.path / "nan.safetensors"); }, "a NaN weight was taken");
  EXPECT_NE(nan.find("critic.layers.0.bias"), std::string::npos) << nan;
}

TEST(PpoCheckpoint, AnEnvironmentWithoutStateCannotBeCheckpointed) {
  struct Stateless : test::PointMassEnv {
    nlohmann::json save_state() const override { return Environment::save_state(); }
  };
  PpoTrainer trainer(toy_config(), [](int) { return std::make_unique<Stateless>(); });
  test::TempDir dir;
  EXPECT_THROW(save_ppo_checkpoint(trainer, dir.path / "x.safetensors"), std::logic_error);
  EXPECT_FALSE(std::filesystem::exists(dir.path / "x.safetensors"));
}
