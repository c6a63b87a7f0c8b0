// SET's hand-derived backward pass against central finite differences, in double, per tensor.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "estimator/set/set_forward.h"

using namespace set;

namespace {

struct Problem {
  SetConfig config;
  SetLayout layout;
  std::vector<double> params, obs, priv, target;
  SetBatch<double> batch() const { return {2, config.context, obs.data(), priv.data(), target.data()}; }
};

Problem make_problem(double dropout) {
  Problem p;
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

double loss(const Problem& p, const std::vector<double>& params, double dropout) {
  SetCache<double> cache;
  return set_forward(p.config, p.layout, params.data(), p.batch(), dropout, 99, cache);
}

void check_gradients(double dropout) {
  Problem p = make_problem(dropout);
  SetCache<double> cache;
  set_forward(p.config, p.layout, p.params.data(), p.batch(), dropout, 99, cache);
  std::vector<double> grad(p.params.size(), 0.0);
  set_backward(p.config, p.layout, p.params.data(), p.batch(), cache, 1.0, grad.data());
  const double eps = 1e-5;
  std::vector<double> w = p.params;
  for (const auto& t : p.layout.params.tensors()) {
    double diff2 = 0, norm_a = 0, norm_fd = 0;
    for (size_t i = t.offset; i < t.offset + t.count; ++i) {
      const double saved = w[i];
      w[i] = saved + eps;
      double up = loss(p, w, dropout);
      w[i] = saved - eps;
      double down = loss(p, w, dropout);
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
