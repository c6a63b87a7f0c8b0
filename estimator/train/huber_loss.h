#pragma once
// The Huber loss on the models' predictions, for training on data where a few rows (a falling,
// tumbling trunk) carry errors far above the rest: per element r = pred - target, r² while
// |r| ≤ δ and 2δ|r| - δ² beyond (equal to the squared error near 0, its slope capped at 2δ), so
// such rows pull on the weights no harder than a row with |r| = δ. In normalized units; a
// training config's "huber_delta" (absent or 0: the squared error).
//
// The models' backward passes are those of the squared error, d/dpred = 2 (pred - target). For
// the Huber loss they are run against a surrogate target, pred - clip(r, -δ, δ), whose
// squared-error gradient at pred is the Huber loss's: no model carries a loss of its own.
#include <cstddef>
#include <string>
#include <vector>

namespace set {

// What a run with this δ minimizes and validates, for reports and figure axes: "normalized MSE"
// (δ 0) or "normalized Huber loss (δ 0.1)".
std::string training_loss_name(double delta);

// The Huber loss summed over n elements; writes the surrogate targets into surrogate (n).
double huber_surrogate(const float* pred, const float* target, size_t n, double delta, float* surrogate);

// One training worker's targets for a model's squared-error backward pass.
class HuberTargets {
 public:
  explicit HuberTargets(double delta = 0) : delta_(delta) {}
  // δ 0: target itself, loss untouched. δ > 0: the surrogates of huber_surrogate, loss set to the
  // Huber loss of pred against target (n elements each).
  const float* fit(const float* pred, const float* target, size_t n, double& loss);

 private:
  double delta_;
  std::vector<float> surrogate_;
};

}  // namespace set
