// SET's hand-derived backward pass against central finite differences, in double, per tensor: the
// plain pass and the unrolled one that backpropagates through its fed-back predictions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "estimator/set/set_forward.h"
#include "estimator/set/set_unroll.h"

using namespace set;

namespace {

struct Problem {
  SetConfig config;
  SetLayout layout;
  std::vector<double> params, obs, priv, target;
  SetBatch<double> batch() const { return {2, config.context, obs.data(), priv.data(), target.data()}; }
};

Problem make_problem(double dropout, bool feedback = true) {
  Problem p;
  p.config.feedback = feedback;
  p.config.d_model = 16;
  p.config.heads = 2;
  p.config.blocks = 2;
  p.config.context = 4;
  p.config.dropout = dropout;
  p.layout = make_set_layout(p.config);
  Rng rng(11);
  // Random weights of a healthy size (GPT init is tiny and would hide errors in deep layers).
  for (const auto& t : p.layout.params.tensors())
    for (size_t i = 0; i < t.count; ++i) {
      bool gain = t.name.find("ln") != std::string::npos && t.name.ends_with(".weight");
      p.params.push_back((gain ? 1.0 : 0.0) + 0.3 * rng.normal());
    }
  const int rows = 2 * p.config.context;
  for (int i = 0; i < rows * p.config.obs_dim; ++i) p.obs.push_back(rng.normal());
  for (int i = 0; i < rows * p.config.priv_dim; ++i) p.priv.push_back(rng.normal());
  for (int i = 0; i < rows * p.config.priv_dim; ++i) p.target.push_back(rng.normal());
  return p;
}

// The loss of the plain pass (unroll 0) or of the last of `unroll` fed-back passes.
double loss(const Problem& p, const std::vector<double>& params, double dropout, int unroll) {
  if (unroll == 0) {
    SetCache<double> cache;
    return set_forward(p.config, p.layout, params.data(), p.batch(), dropout, 99, cache);
  }
  SetUnrollCache<double> cache;
  return set_unrolled_forward(p.config, p.layout, params.data(), p.batch(), unroll, dropout, 99, cache);
}

std::vector<double> analytic_gradient(const Problem& p, double dropout, int unroll) {
  std::vector<double> grad(p.params.size(), 0.0);
  if (unroll == 0) {
    SetCache<double> cache;
    set_forward(p.config, p.layout, p.params.data(), p.batch(), dropout, 99, cache);
    set_backward(p.config, p.layout, p.params.data(), p.batch(), cache, 1.0, grad.data());
  } else {
    SetUnrollCache<double> cache;
    set_unrolled_forward(p.config, p.layout, p.params.data(), p.batch(), unroll, dropout, 99, cache);
    set_unrolled_backward(p.config, p.layout, p.params.data(), p.batch(), cache, true, 1.0, grad.data());
  }
  return grad;
}

void check_gradients(double dropout, int unroll = 0, bool feedback = true) {
  Problem p = make_problem(dropout, feedback);
  const std::vector<double> grad = analytic_gradient(p, dropout, unroll);
  const double eps = 1e-5;
  std::vector<double> w = p.params;
  for (const auto& t : p.layout.params.tensors()) {
    double diff2 = 0, norm_a = 0, norm_fd = 0;
    for (size_t i = t.offset; i < t.offset + t.count; ++i) {
      const double saved = w[i];
      w[i] = saved + eps;
      double up = loss(p, w, dropout, unroll);
      w[i] = saved - eps;
      double down = loss(p, w, dropout, unroll);
      w[i] = saved;
      double fd = (up - down) / (2 * eps);
      diff2 += (fd - grad[i]) * (fd - grad[i]);
      norm_a += grad[i] * grad[i];
      norm_fd += fd * fd;
    }
    double rel = std::sqrt(diff2) / std::max({std::sqrt(norm_a), std::sqrt(norm_fd), 1e-12});
    if (std::getenv("SET_PRINT_REL"))  // prints every tensor's error
      printf("%s %.3g\n", t.name.c_str(), rel);
    EXPECT_LT(rel, 1e-6) << t.name << ": relative error " << rel << " (|grad| " << std::sqrt(norm_a) << ")";
    EXPECT_GT(norm_a, 0.0) << t.name << " gets no gradient";
  }
}

}  // namespace

TEST(SetBackward, MatchesFiniteDifferencesForEveryTensor) { check_gradients(0.0); }

TEST(SetBackward, MatchesFiniteDifferencesWithDropoutMasksFixedBySeed) { check_gradients(0.2); }

TEST(SetBackward, UnrolledPassesMatchFiniteDifferencesThroughTheFedBackPredictions) { check_gradients(0.0, 2); }

TEST(SetBackward, UnrolledPassesWithDropoutMatchFiniteDifferences) { check_gradients(0.2, 1); }

// Without the gradient through the feedback, the unrolled backward pass is the plain one on the
// last pass's inputs, and it differs from the full gradient (the feedback path carries some).
TEST(SetBackward, UnrolledWithoutFeedbackGradientIsThePlainPassOnTheFedBackInputs) {
  Problem p = make_problem(0.0);
  SetUnrollCache<double> cache;
  set_unrolled_forward(p.config, p.layout, p.params.data(), p.batch(), 2, 0.0, 99, cache);
  std::vector<double> detached(p.params.size(), 0.0), plain(p.params.size(), 0.0);
  set_unrolled_backward(p.config, p.layout, p.params.data(), p.batch(), cache, false, 1.0, detached.data());
  SetBatch<double> last = p.batch();
  last.priv = cache.fed[1].data();
  SetCache<double> plain_cache;
  set_forward(p.config, p.layout, p.params.data(), last, 0.0, 99, plain_cache);
  set_backward(p.config, p.layout, p.params.data(), last, plain_cache, 1.0, plain.data());
  EXPECT_EQ(detached, plain);
  EXPECT_NE(detached, analytic_gradient(p, 0.0, 2));
}

TEST(SetBackward, WithoutFeedbackMatchesFiniteDifferences) { check_gradients(0.2, 0, false); }
