#include "rl/running_normalizer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "estimator/io/format_error.h"

namespace set {

RunningNormalizer::RunningNormalizer(int dim, double clip, double epsilon)
    : mean_(dim, 0.0), m2_(dim, 0.0), clip_(clip), epsilon_(epsilon) {}

void RunningNormalizer::update(const float* batch, int rows) {
  if (frozen_ || rows <= 0) return;
  const int d = dim();
  std::vector<double> mean(d, 0.0), m2(d, 0.0);
  for (int r = 0; r < rows; ++r)
    for (int j = 0; j < d; ++j) mean[j] += batch[static_cast<size_t>(r) * d + j];
  for (int j = 0; j < d; ++j) mean[j] /= rows;
  for (int r = 0; r < rows; ++r)
    for (int j = 0; j < d; ++j) {
      const double dev = batch[static_cast<size_t>(r) * d + j] - mean[j];
      m2[j] += dev * dev;
    }
  merge(rows, mean, m2);
}

void RunningNormalizer::merge(double count, const std::vector<double>& mean, const std::vector<double>& m2) {
  if (frozen_ || count <= 0) return;
  if (mean.size() != mean_.size() || m2.size() != m2_.size())
    throw std::invalid_argument("RunningNormalizer::merge: statistics of " + std::to_string(mean.size()) +
                                " values for a normalizer of " + std::to_string(mean_.size()));
  const double total = count_ + count;
  for (size_t j = 0; j < mean_.size(); ++j) {
    const double delta = mean[j] - mean_[j];
    mean_[j] += delta * count / total;
    m2_[j] += m2[j] + delta * delta * count_ * count / total;
  }
  count_ = total;
}

std::vector<double> RunningNormalizer::variance() const {
  std::vector<double> var(mean_.size(), 1.0);
  if (count_ > 0)
    for (size_t j = 0; j < var.size(); ++j) var[j] = m2_[j] / count_;
  return var;
}

void RunningNormalizer::normalize(const float* batch, int rows, float* out) const {
  const int d = dim();
  const std::vector<double> var = variance();
  std::vector<double> inv_std(d);
  for (int j = 0; j < d; ++j) inv_std[j] = 1.0 / (std::sqrt(var[j]) + epsilon_);
  for (int r = 0; r < rows; ++r)
    for (int j = 0; j < d; ++j) {
      const size_t i = static_cast<size_t>(r) * d + j;
      out[i] = static_cast<float>(std::clamp((batch[i] - mean_[j]) * inv_std[j], -clip_, clip_));
    }
}

nlohmann::json RunningNormalizer::to_json() const {
  return {{"count", count_}, {"mean", mean_}, {"m2", m2_}, {"clip", clip_}, {"epsilon", epsilon_}, {"frozen", frozen_}};
}

RunningNormalizer RunningNormalizer::from_json(const nlohmann::json& json, const std::string& source) {
  auto fail = [&](const std::string& what) -> void { throw FormatError(source + ": observation normalizer: " + what); };
  if (!json.is_object()) fail("expected an object");
  for (const char* key : {"count", "clip", "epsilon"})
    if (!json.contains(key) || !json[key].is_number()) fail(std::string("'") + key + "' must be a number");
  if (!json.contains("frozen") || !json["frozen"].is_boolean()) fail("'frozen' must be true or false");
  auto numbers = [&](const char* key) {
    if (!json.contains(key) || !json[key].is_array()) fail(std::string("'") + key + "' must be an array of numbers");
    std::vector<double> out;
    for (const auto& v : json[key]) {
      if (!v.is_number()) fail(std::string("'") + key + "' must be an array of numbers");
      out.push_back(v.get<double>());
    }
    return out;
  };
  RunningNormalizer n(0, json["clip"].get<double>(), json["epsilon"].get<double>());
  n.mean_ = numbers("mean");
  n.m2_ = numbers("m2");
  if (n.mean_.size() != n.m2_.size()) fail("'mean' and 'm2' differ in length");
  n.count_ = json["count"].get<double>();
  if (!(n.count_ >= 0)) fail("'count' must be at least 0");
  n.frozen_ = json["frozen"].get<bool>();
  return n;
}

}  // namespace set
