#pragma once
// Observation normalization for PPO with running statistics: every batch of observations is merged
// into a running count, mean and sum of squared deviations (Chan et al.'s parallel form of
// Welford's update), so the result equals the two-pass mean and variance of everything seen so far.
//   normalize: clamp((x - mean) / (sqrt(var) + epsilon), -clip, clip), var the population variance.
// Before any data the mean is 0 and the variance 1. Frozen, update() leaves the statistics as they
// are (for deployment, or once a run has settled).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace set {

class RunningNormalizer {
 public:
  explicit RunningNormalizer(int dim = 0, double clip = 5.0, double epsilon = 1e-2);

  // Merges the statistics of batch (rows, dim), unless frozen.
  void update(const float* batch, int rows);
  // Merges precomputed batch statistics (count rows, their mean and sum of squared deviations).
  void merge(double count, const std::vector<double>& mean, const std::vector<double>& m2);
  // out (rows, dim) = the normalized, clipped batch; out may be batch itself.
  void normalize(const float* batch, int rows, float* out) const;

  void set_frozen(bool frozen) { frozen_ = frozen; }
  bool frozen() const { return frozen_; }
  int dim() const { return static_cast<int>(mean_.size()); }
  double count() const { return count_; }
  double clip() const { return clip_; }
  const std::vector<double>& mean() const { return mean_; }
  std::vector<double> variance() const;  // population variance; 1 before any data

  // The whole state (doubles round-trip exactly through nlohmann-json's number output).
  nlohmann::json to_json() const;
  // Throws FormatError "<source>: ..." for a missing key, a wrong type or a wrong length.
  static RunningNormalizer from_json(const nlohmann::json& json, const std::string& source);

 private:
  std::vector<double> mean_, m2_;
  double count_ = 0;
  double clip_, epsilon_;
  bool frozen_ = false;
};

}  // namespace set
