#pragma once
// A toy environment for the PPO tests: a 1-D point mass that must reach a target and stay there.
//   obs (3): position error x - target, velocity v, target;  action (1): force, clipped to [-1, 1]
//   v <- 0.9 v + 0.2 a + N(0, 0.01^2);  x <- x + 0.1 v;  reward exp(-4 (x - target)^2)
//   done when |x| > 2 (it left the track); truncated after 40 steps.
// Start and target are uniform in [-1, 1] from the reset seed; the velocity noise comes from the
// env's own Rng, so its state is part of save_state().
#include <algorithm>
#include <cmath>

#include "common/random.h"
#include "rl/vec_env.h"

namespace set::test {

class PointMassEnv : public Environment {
 public:
  static constexpr int kEpisodeSteps = 40;
  int obs_dim() const override { return 3; }
  int act_dim() const override { return 1; }
  std::string name() const override { return "point mass"; }

  void reset(uint64_t seed, std::span<float> obs) override {
    rng_ = Rng(seed);
    x_ = rng_.uniform(-1, 1);
    target_ = rng_.uniform(-1, 1);
    v_ = 0;
    t_ = 0;
    observe(obs);
  }

  StepOutcome step(std::span<const float> action, std::span<float> obs) override {
    const double force = std::clamp(static_cast<double>(action[0]), -1.0, 1.0);
    v_ = 0.9 * v_ + 0.2 * force + 0.01 * rng_.normal();
    x_ += 0.1 * v_;
    ++t_;
    observe(obs);
    const double error = x_ - target_;
    StepOutcome out;
    out.reward = static_cast<float>(std::exp(-4 * error * error));
    out.done = std::abs(x_) > 2.0;
    out.truncated = t_ >= kEpisodeSteps;
    return out;
  }

  nlohmann::json save_state() const override {
    return {{"x", x_}, {"v", v_}, {"target", target_}, {"t", t_}, {"rng", rng_.state()}};
  }
  void load_state(const nlohmann::json& j) override {
    x_ = j.at("x").get<double>();
    v_ = j.at("v").get<double>();
    target_ = j.at("target").get<double>();
    t_ = j.at("t").get<int>();
    rng_.set_state(j.at("rng").get<uint64_t>());
  }

 private:
  void observe(std::span<float> obs) const {
    obs[0] = static_cast<float>(x_ - target_);
    obs[1] = static_cast<float>(v_);
    obs[2] = static_cast<float>(target_);
  }
  Rng rng_{0};
  double x_ = 0, v_ = 0, target_ = 0;
  int t_ = 0;
};

}  // namespace set::test
