#include "rl/actor_policy.h"

#include <cmath>

#include "estimator/io/format_error.h"
#include "estimator/io/safetensors.h"
#include "estimator/nn/params.h"

namespace set {

namespace {

int positive_int(const std::string& text, const std::string& key, const std::string& source) {
  size_t used = 0;
  long v = 0;
  try {
    v = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || v < 0 || v > 1'000'000)
    throw FormatError(source + ": metadata '" + key + "' is not a count: '" + text + "'");
  return static_cast<int>(v);
}

nlohmann::json json_meta(const TensorFile& f, const std::string& key) {
  try {
    return nlohmann::json::parse(f.meta(key));
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(f.source + ": metadata '" + key + "' is not JSON: " + e.what());
  }
}

}  // namespace

ActorPolicy ActorPolicy::load(const std::filesystem::path& file) {
  const TensorFile f = read_safetensors(file);
  const std::string src = file.string();
  if (f.meta("format") != "set-inspector-rl-policy")
    throw FormatError(src + ": not a policy file (format '" + f.meta("format") + "', want 'set-inspector-rl-policy')");
  ActorPolicy p;
  p.source_ = src;
  p.run_config_ = json_meta(f, "config");
  const int obs_dim = positive_int(f.meta("obs_dim"), "obs_dim", src);
  const int act_dim = positive_int(f.meta("act_dim"), "act_dim", src);
  p.iteration_ = positive_int(f.meta("iteration"), "iteration", src);
  const std::string normalized = f.meta("normalized");
  if (normalized != "true" && normalized != "false")
    throw FormatError(src + ": metadata 'normalized' must be 'true' or 'false', not '" + normalized + "'");
  p.normalized_ = normalized == "true";
  std::vector<int> hidden;
  try {
    hidden = p.run_config_.at("trainer").at("actor_hidden").get<std::vector<int>>();
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(src + ": metadata 'config' has no trainer.actor_hidden list: " + e.what());
  }
  for (int h : hidden)
    if (h < 1 || h > 65536) throw FormatError(src + ": trainer.actor_hidden holds a width of " + std::to_string(h));
  if (obs_dim < 1 || act_dim < 1) throw FormatError(src + ": obs_dim and act_dim must be at least 1");

  ParamList list;
  p.net_ = add_elu_mlp(list, "actor", obs_dim, hidden, act_dim);
  list.add("actor.log_std", {act_dim}, false);
  const size_t mean_at = list.add("normalizer.mean", {obs_dim}, false);
  const size_t std_at = list.add("normalizer.std", {obs_dim}, false);
  std::vector<float> all(list.total());
  params_from_file(list, f, all.data());  // every tensor present with its shape and finite, nothing else
  p.params_ = all;

  p.normalizer_ = RunningNormalizer::from_json(json_meta(f, "normalizer"), src + ": metadata 'normalizer'");
  if (p.normalizer_.dim() != obs_dim)
    throw FormatError(src + ": the normalizer has " + std::to_string(p.normalizer_.dim()) + " entries, obs_dim is " +
                      std::to_string(obs_dim));
  p.normalizer_.set_frozen(true);
  // The tensors are the normalizer's statistics rounded to float: they must agree with it.
  const std::vector<double> var = p.normalizer_.variance();
  for (int i = 0; i < obs_dim; ++i) {
    const double m = p.normalizer_.mean()[i], s = std::sqrt(var[i]);
    if (std::abs(all[mean_at + i] - m) > 1e-5 * (1 + std::abs(m)) || std::abs(all[std_at + i] - s) > 1e-5 * (1 + s))
      throw FormatError(src + ": normalizer.mean / normalizer.std disagree with the metadata's normalizer at entry " +
                        std::to_string(i));
  }
  p.input_.assign(obs_dim, 0.f);
  return p;
}

void ActorPolicy::act(std::span<const float> obs, std::span<float> action) {
  if (static_cast<int>(obs.size()) != obs_dim() || static_cast<int>(action.size()) != act_dim())
    throw std::invalid_argument("ActorPolicy::act: " + std::to_string(obs.size()) + " observations and " +
                                std::to_string(action.size()) + " actions, the policy has " +
                                std::to_string(obs_dim()) + " and " + std::to_string(act_dim()));
  if (normalized_)
    normalizer_.normalize(obs.data(), 1, input_.data());
  else
    std::copy(obs.begin(), obs.end(), input_.begin());
  elu_mlp_forward(net_, params_.data(), 1, input_.data(), cache_);
  for (int a = 0; a < act_dim(); ++a) action[a] = cache_.out(0, a);
}

}  // namespace set
