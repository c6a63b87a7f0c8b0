// PPO's pieces without a training loop: GAE against a hand-computed rollout, the observation
// normalizer's merged statistics, the Gaussian policy's formulas, the PPO loss gradient against
// finite differences (clipped and unclipped samples), and the config reader's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/config_reader.h"
#include "estimator/io/format_error.h"
#include "rl/actor_critic.h"
#include "rl/gae.h"
#include "rl/ppo.h"
#include "rl/ppo_loss.h"
#include "rl/running_normalizer.h"
#include "tests/common/error_text.h"

using namespace set;

TEST(Gae, MatchesHandComputedRolloutWithDoneAndTruncation) {
  // T = 4 steps, N = 2 envs, gamma 0.9, lambda 0.8 (gamma lambda = 0.72); time-major (t * 2 + e).
  // env 0: done after t = 1, truncated after t = 3 with V(final obs) = 2 (last_values[0] = 10 unused)
  //   t=3: 4 + 0.9 * 2.0 - 0.8 = 5.0
  //   t=2: 3 + 0.9 * 0.8 - 0.7 + 0.72 * 5.0 = 6.62
  //   t=1: 2 - 0.6 = 1.4 (terminal: no bootstrap, nothing from t=2)
  //   t=0: 1 + 0.9 * 0.6 - 0.5 + 0.72 * 1.4 = 2.048
  // env 1: no episode end, last_values[1] = 1
  //   t=3: 2 + 0.9 * 1.0 - 0.4 = 2.5
  //   t=2: 0 + 0.9 * 0.4 + 0.3 + 0.72 * 2.5 = 2.46
  //   t=1: -1 + 0.9 * -0.3 - 0.2 + 0.72 * 2.46 = 0.3012
  //   t=0: 0.5 + 0.9 * 0.2 - 0.1 + 0.72 * 0.3012 = 0.796864
  const std::vector<float> rewards = {1, 0.5f, 2, -1, 3, 0, 4, 2};
  const std::vector<float> values = {0.5f, 0.1f, 0.6f, 0.2f, 0.7f, -0.3f, 0.8f, 0.4f};
  const std::vector<uint8_t> done = {0, 0, 1, 0, 0, 0, 0, 0};
  const std::vector<uint8_t> truncated = {0, 0, 0, 0, 0, 0, 1, 0};
  const std::vector<float> final_values = {0, 0, 0, 0, 0, 0, 2.0f, 0};
  const std::vector<float> last_values = {10, 1};
  GaeRollout r{
      4, 2, rewards.data(), values.data(), done.data(), truncated.data(), final_values.data(), last_values.data()};
  std::vector<float> adv(8), ret(8);
  compute_gae(r, 0.9, 0.8, adv.data(), ret.data());
  const std::vector<double> expected = {2.048, 0.796864, 1.4, 0.3012, 6.62, 2.46, 5.0, 2.5};
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(adv[i], expected[i], 1e-5) << "row " << i;
    EXPECT_NEAR(ret[i], expected[i] + values[i], 1e-5) << "row " << i;
  }
}

TEST(Gae, DoneWinsOverTruncatedAtTheSameStep) {
  const std::vector<float> rewards = {1}, values = {0.25f}, final_values = {100}, last_values = {100};
  const std::vector<uint8_t> done = {1}, truncated = {1};
  GaeRollout r{
      1, 1, rewards.data(), values.data(), done.data(), truncated.data(), final_values.data(), last_values.data()};
  float adv = 0, ret = 0;
  compute_gae(r, 0.99, 0.95, &adv, &ret);
  EXPECT_FLOAT_EQ(adv, 0.75f);
  EXPECT_FLOAT_EQ(ret, 1.0f);
}

namespace {
std::vector<float> random_batch(int rows, int dim, double offset, double scale, uint64_t seed) {
  Rng rng(seed);
  std::vector<float> x(static_cast<size_t>(rows) * dim);
  for (int r = 0; r < rows; ++r)
    for (int j = 0; j < dim; ++j)
      x[static_cast<size_t>(r) * dim + j] = static_cast<float>(offset * (j + 1) + scale * (j + 1) * rng.normal());
  return x;
}
}  // namespace

TEST(RunningNormalizer, MergedBatchStatisticsEqualTwoPassMeanAndVariance) {
  const int dim = 3;
  RunningNormalizer n(dim);
  std::vector<float> all;
  for (auto [rows, seed] : {std::pair{5, 1}, {17, 2}, {1, 3}, {40, 4}}) {
    std::vector<float> b =
        random_batch(rows, dim, 1000.0, 0.5, seed);  // far from 0: a naive sum of squares loses digits
    n.update(b.data(), rows);
    all.insert(all.end(), b.begin(), b.end());
  }
  const int rows = static_cast<int>(all.size()) / dim;
  ASSERT_EQ(n.count(), rows);
  const std::vector<double> var = n.variance();
  for (int j = 0; j < dim; ++j) {
    double mean = 0;
    for (int r = 0; r < rows; ++r) mean += all[r * dim + j];
    mean /= rows;
    double ss = 0;
    for (int r = 0; r < rows; ++r) ss += (all[r * dim + j] - mean) * (all[r * dim + j] - mean);
    EXPECT_NEAR(n.mean()[j], mean, 1e-9 * std::abs(mean)) << j;
    EXPECT_NEAR(var[j], ss / rows, 1e-9 * (ss / rows)) << j;
  }
}

TEST(RunningNormalizer, NormalizesToUnitScaleAndClipsAtFiveSigma) {
  RunningNormalizer n(1, 5.0, 0.0);
  const std::vector<float> batch = {1, 3};  // mean 2, population std 1
  n.update(batch.data(), 2);
  const std::vector<float> x = {2, 3, 0.5f, 100, -100};
  std::vector<float> y(5);
  n.normalize(x.data(), 5, y.data());
  EXPECT_FLOAT_EQ(y[0], 0);
  EXPECT_FLOAT_EQ(y[1], 1);
  EXPECT_FLOAT_EQ(y[2], -1.5f);
  EXPECT_FLOAT_EQ(y[3], 5);
  EXPECT_FLOAT_EQ(y[4], -5);
}

TEST(RunningNormalizer, IsTheIdentityBeforeDataAndFrozenIgnoresUpdates) {
  RunningNormalizer n(2, 5.0, 0.0);
  const std::vector<float> x = {0.5f, -2};
  std::vector<float> y(2);
  n.normalize(x.data(), 1, y.data());
  EXPECT_FLOAT_EQ(y[0], 0.5f);
  EXPECT_FLOAT_EQ(y[1], -2);
  n.set_frozen(true);
  const std::vector<float> b = random_batch(10, 2, 3.0, 2.0, 7);
  n.update(b.data(), 10);
  EXPECT_EQ(n.count(), 0);
  n.set_frozen(false);
  n.update(b.data(), 10);
  EXPECT_EQ(n.count(), 10);
}

TEST(RunningNormalizer, SaveLoadRoundTripIsBitExact) {
  RunningNormalizer n(4, 3.0);
  for (int k = 0; k < 3; ++k) {
    std::vector<float> b = random_batch(7 + k, 4, 0.3, 1.7, 10 + k);
    n.update(b.data(), 7 + k);
  }
  n.set_frozen(true);
  const nlohmann::json text = nlohmann::json::parse(n.to_json().dump());
  RunningNormalizer m = RunningNormalizer::from_json(text, "norm.json");
  EXPECT_EQ(m.count(), n.count());
  EXPECT_EQ(m.mean(), n.mean());
  EXPECT_EQ(m.variance(), n.variance());
  EXPECT_TRUE(m.frozen());
  const std::vector<float> x = random_batch(5, 4, 0.0, 4.0, 99);
  std::vector<float> a(x.size()), b(x.size());
  n.normalize(x.data(), 5, a.data());
  m.normalize(x.data(), 5, b.data());
  EXPECT_EQ(a, b);

  nlohmann::json bad = text;
  bad["mean"] = {1.0};
  try {
    RunningNormalizer::from_json(bad, "norm.json");
    FAIL() << "a mean of the wrong length was accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("norm.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RunningNormalizer::from_json(nlohmann::json::array(), "norm.json"), FormatError);
}

TEST(PpoActorCritic, GaussianLogProbAndEntropyMatchTheClosedForm) {
  const double pi = 3.14159265358979323846;
  const double action[2] = {1.0, -0.5}, mean[2] = {0.0, 0.5}, log_std[2] = {std::log(2.0), 0.0};
  const double expected = -0.5 * 0.25 - std::log(2.0) - 0.5 * std::log(2 * pi) - 0.5 * 1.0 - 0.5 * std::log(2 * pi);
  EXPECT_NEAR(gaussian_log_prob(action, mean, log_std, 2), expected, 1e-12);
  EXPECT_NEAR(gaussian_entropy(log_std, 2), std::log(2.0) + 1.0 + std::log(2 * pi), 1e-12);
}

TEST(PpoActorCritic, StartsWithTheInitialStdAndSamplesAroundTheMean) {
  ActorCriticConfig c;
  c.obs_dim = 3;
  c.act_dim = 2;
  c.actor_hidden = {16};
  c.critic_hidden = {16, 8};
  c.init_std = 0.5;
  ActorCritic ac(c, 3);
  EXPECT_FLOAT_EQ(ac.log_std()[0], static_cast<float>(std::log(0.5)));
  const int B = 2000;
  std::vector<float> obs(static_cast<size_t>(B) * 3, 0.25f);  // one state, many samples
  std::vector<Rng> rngs;
  for (int b = 0; b < B; ++b) rngs.emplace_back(derive_seed("test", 1, b));
  const ActorCritic::Sample& s = ac.act(obs.data(), B, rngs.data());
  const RowMat<float> mean = ac.mean_action(obs.data(), 1);
  for (int a = 0; a < 2; ++a) {
    const double m = s.action.col(a).cast<double>().mean();
    const double sd = std::sqrt((s.action.col(a).cast<double>().array() - m).square().mean());
    EXPECT_NEAR(m, mean(0, a), 0.05);
    EXPECT_NEAR(sd, 0.5, 0.05);
    EXPECT_FLOAT_EQ(s.mean(7, a), mean(0, a));
  }
  EXPECT_NEAR(s.log_prob(5), gaussian_log_prob(&s.action(5, 0), &s.mean(5, 0), ac.log_std(), 2), 1e-6);
  EXPECT_FLOAT_EQ(ac.value(obs.data(), 1)(0), s.value(0));
}

namespace {

struct LossCase {
  ActorCriticConfig config;
  ActorCriticLayout layout;
  std::vector<double> params, obs, actions, old_log_prob, old_value, old_mean, old_log_std, advantages, returns;
  PpoMinibatch<double> batch() const {
    return {static_cast<int>(returns.size()),
            obs.data(),
            actions.data(),
            old_log_prob.data(),
            old_value.data(),
            old_mean.data(),
            old_log_std.data(),
            advantages.data(),
            returns.data()};
  }
};

// A minibatch whose rollout policy and values differ from the current ones by up to +-0.6 in log
// ratio and +-0.5 in value, so that with clip 0.2 some samples are clipped and some not.
LossCase make_loss_case(int B) {
  LossCase c;
  c.config.obs_dim = 3;
  c.config.act_dim = 2;
  c.config.actor_hidden = {8, 6};
  c.config.critic_hidden = {7};
  c.layout = make_actor_critic_layout(c.config);
  Rng rng(11);
  for (size_t i = 0; i < c.layout.params.total(); ++i) c.params.push_back(0.5 * rng.normal());
  for (int a = 0; a < 2; ++a) c.params[c.layout.log_std + a] = rng.uniform(-0.5, 0.3);
  for (int i = 0; i < B * 3; ++i) c.obs.push_back(rng.normal());
  for (int i = 0; i < B * 2; ++i) c.actions.push_back(rng.normal());
  ActorCriticCache<double> cache;
  actor_critic_forward(c.layout, c.params.data(), B, c.obs.data(), cache);
  for (int b = 0; b < B; ++b) {
    const double lp = gaussian_log_prob(&c.actions[b * 2], &cache.actor.out(b, 0), &c.params[c.layout.log_std], 2);
    c.old_log_prob.push_back(lp + rng.uniform(-0.6, 0.6));
    c.old_value.push_back(cache.critic.out(b, 0) + rng.uniform(-0.5, 0.5));
    c.advantages.push_back(rng.normal());
    c.returns.push_back(cache.critic.out(b, 0) + rng.normal());
    for (int a = 0; a < 2; ++a) c.old_mean.push_back(cache.actor.out(b, a) + 0.1 * rng.normal());
  }
  for (int a = 0; a < 2; ++a) c.old_log_std.push_back(c.params[c.layout.log_std + a] + 0.1 * rng.normal());
  return c;
}

}  // namespace

TEST(PpoLoss, GradientMatchesCentralFiniteDifferencesForActorLogStdAndCritic) {
  const int B = 24;
  for (bool clipped_value : {true, false}) {
    LossCase c = make_loss_case(B);
    PpoLossConfig lc;
    lc.clipped_value_loss = clipped_value;
    lc.entropy_coef = 0.05;
    lc.value_coef = 0.7;
    ActorCriticCache<double> cache;
    std::vector<double> grad(c.params.size(), 0.0);
    const PpoLossTerms<double> terms = ppo_loss(lc, c.layout, c.params.data(), c.batch(), cache, grad.data());
    // Both regions of the surrogate and of the value loss are exercised.
    EXPECT_GT(terms.clip_fraction, 0.15);
    EXPECT_LT(terms.clip_fraction, 0.85);
    int value_clipped = 0;
    for (int b = 0; b < B; ++b) value_clipped += std::abs(cache.critic.out(b, 0) - c.old_value[b]) > lc.clip;
    EXPECT_GT(value_clipped, 2);
    EXPECT_LT(value_clipped, B - 2);
    EXPECT_GT(terms.kl, 0.0);

    for (const auto& t : c.layout.params.tensors()) {
      double diff2 = 0, norm = 0;
      for (size_t i = t.offset; i < t.offset + t.count; ++i) {
        const double saved = c.params[i];
        ActorCriticCache<double> scratch;
        c.params[i] = saved + 1e-6;
        const double up =
            ppo_loss(lc, c.layout, c.params.data(), c.batch(), scratch, static_cast<double*>(nullptr)).loss;
        c.params[i] = saved - 1e-6;
        const double down =
            ppo_loss(lc, c.layout, c.params.data(), c.batch(), scratch, static_cast<double*>(nullptr)).loss;
        c.params[i] = saved;
        const double fd = (up - down) / 2e-6;
        diff2 += (fd - grad[i]) * (fd - grad[i]);
        norm += grad[i] * grad[i];
      }
      EXPECT_GT(norm, 0.0) << t.name;
      EXPECT_LT(std::sqrt(diff2 / norm), 1e-6) << t.name << (clipped_value ? " (clipped value loss)" : "");
    }
  }
}

TEST(PpoLoss, EveryClippedSampleContributesNoPolicyGradient) {
  // With every ratio far outside the clip range on the side where the clipped term is the
  // minimum, the surrogate is flat: only the value loss and the entropy bonus move the actor.
  LossCase c = make_loss_case(16);
  ActorCriticCache<double> cache;
  actor_critic_forward(c.layout, c.params.data(), 16, c.obs.data(), cache);
  for (int b = 0; b < 16; ++b) {
    const double lp = gaussian_log_prob(&c.actions[b * 2], &cache.actor.out(b, 0), &c.params[c.layout.log_std], 2);
    // A > 0 with ratio e^1 > 1.2, A < 0 with ratio e^-1 < 0.8: the clipped term is the smaller one.
    c.old_log_prob[b] = c.advantages[b] > 0 ? lp - 1.0 : lp + 1.0;
  }
  PpoLossConfig lc;
  lc.entropy_coef = 0.0;
  std::vector<double> grad(c.params.size(), 0.0);
  const PpoLossTerms<double> terms = ppo_loss(lc, c.layout, c.params.data(), c.batch(), cache, grad.data());
  EXPECT_DOUBLE_EQ(terms.clip_fraction, 1.0);
  for (const auto& t : c.layout.params.tensors()) {
    if (t.name.rfind("actor.", 0) != 0) continue;
    for (size_t i = t.offset; i < t.offset + t.count; ++i) EXPECT_EQ(grad[i], 0.0) << t.name;
  }
}

TEST(PpoConfig, DefaultsAreRslRlsAndTheJsonRoundTrips) {
  PpoConfig c;
  EXPECT_EQ(c.loss.clip, 0.2);
  EXPECT_EQ(c.loss.value_coef, 1.0);
  EXPECT_TRUE(c.loss.clipped_value_loss);
  EXPECT_EQ(c.loss.entropy_coef, 0.01);
  EXPECT_EQ(c.epochs, 5);
  EXPECT_EQ(c.minibatches, 4);
  EXPECT_EQ(c.learning_rate, 1e-3);
  EXPECT_EQ(c.schedule, "adaptive");
  EXPECT_EQ(c.desired_kl, 0.01);
  EXPECT_EQ(c.gamma, 0.99);
  EXPECT_EQ(c.lambda, 0.95);
  EXPECT_EQ(c.max_grad_norm, 1.0);
  EXPECT_EQ(c.steps_per_env, 24);
  c.epochs = 3;
  c.advantage_normalization = "batch";
  EXPECT_TRUE(parse_ppo_config(c.to_json(), "ppo.json") == c);
}

TEST(PpoConfig, ErrorsNameTheFileTheKeyAndTheAllowedRange) {
  auto message = [](const nlohmann::json& j) {
    return test::error_text<ConfigError>([&] { parse_ppo_config(j, "configs/rl/ppo.json"); }, "");
  };
  nlohmann::json j = PpoConfig().to_json();
  j["clip"] = 3.0;
  std::string m = message(j);
  EXPECT_NE(m.find("configs/rl/ppo.json"), std::string::npos) << m;
  EXPECT_NE(m.find("\"clip\""), std::string::npos) << m;
  EXPECT_NE(m.find("[0.001, 1]"), std::string::npos) << m;

  j = PpoConfig().to_json();
  j["schedule"] = "cosine";
  m = message(j);
  EXPECT_NE(m.find("\"schedule\""), std::string::npos) << m;
  EXPECT_NE(m.find("adaptive"), std::string::npos) << m;

  j = PpoConfig().to_json();
  j.erase("gamma");
  EXPECT_NE(message(j).find("\"gamma\": missing"), std::string::npos) << message(j);

  j = PpoConfig().to_json();
  j["epoch"] = 5;
  EXPECT_NE(message(j).find("epoch"), std::string::npos) << message(j);
}

TEST(PpoAdvantages, NormalizeToZeroMeanAndUnitSampleStd) {
  std::vector<float> a = {1, 2, 3, 4};
  normalize_advantages(a.data(), a.size());
  const double sd = std::sqrt(5.0 / 3.0);  // unbiased std of 1..4
  EXPECT_NEAR(a[0], -1.5 / sd, 1e-6);
  EXPECT_NEAR(a[3], 1.5 / sd, 1e-6);
}
