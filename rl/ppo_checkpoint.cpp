#include "rl/ppo_checkpoint.h"

#include <algorithm>
#include <cmath>

#include "estimator/io/safetensors.h"

namespace set {

namespace {

constexpr const char* kFormat = "set-inspector-ppo-checkpoint";

// The checkpoint's tensors as one list over one flat buffer: the model, then the optimizer, then
// the envs' observations.
struct CheckpointLayout {
  ParamList list;
  size_t exp_avg = 0, exp_avg_sq = 0, observation = 0;
};

CheckpointLayout checkpoint_layout(const PpoTrainer& trainer) {
  CheckpointLayout c;
  const ParamList& model = trainer.model().layout().params;
  for (const auto& t : model.tensors()) c.list.add(t.name, t.shape, t.decay);
  const auto total = static_cast<int64_t>(model.total());
  c.exp_avg = c.list.add("optimizer.exp_avg", {total}, false);
  c.exp_avg_sq = c.list.add("optimizer.exp_avg_sq", {total}, false);
  c.observation = c.list.add("envs.observation", {trainer.config().num_envs, trainer.model().config().obs_dim}, false);
  return c;
}

// The config as the checkpoint compares it: the thread count does not change a run.
nlohmann::json comparable_config(const PpoTrainer& trainer) {
  nlohmann::json j = trainer.config().to_json();
  j.erase("threads");
  j["obs_dim"] = trainer.model().config().obs_dim;
  j["act_dim"] = trainer.model().config().act_dim;
  return j;
}

template <typename T>
nlohmann::json finite_array(const T& values, const char* what) {
  for (double v : values)
    if (!std::isfinite(v)) throw std::invalid_argument(std::string("PPO checkpoint: ") + what + " is not finite");
  return nlohmann::json(values);
}

}  // namespace

void save_ppo_checkpoint(const PpoTrainer& t, const std::filesystem::path& file) {
  const CheckpointLayout L = checkpoint_layout(t);
  std::vector<float> flat(L.list.total());
  const std::vector<float>& params = t.model().params();
  std::copy(params.begin(), params.end(), flat.begin());
  const AdamW& adam = t.ppo().optimizer();
  std::copy(adam.first_moment().begin(), adam.first_moment().end(), flat.begin() + L.exp_avg);
  std::copy(adam.second_moment().begin(), adam.second_moment().end(), flat.begin() + L.exp_avg_sq);
  std::copy(t.obs_.begin(), t.obs_.end(), flat.begin() + L.observation);

  nlohmann::json envs = nlohmann::json::array();
  for (const auto& env : t.envs_) envs.push_back(env->save_state());
  std::vector<uint64_t> action_rngs;
  for (const Rng& r : t.action_rngs_) action_rngs.push_back(r.state());
  nlohmann::json state = {{"iteration", t.iteration_},
                          {"env_steps", t.env_steps_},
                          {"learning_rate", t.ppo_.learning_rate()},
                          {"adam_steps", adam.steps_taken()},
                          {"normalizer", t.normalizer_.to_json()},
                          {"shuffle_rng", t.ppo_.shuffle_rng().state()},
                          {"action_rngs", action_rngs},
                          {"episodes_started", t.episodes_started_},
                          {"episode_return", finite_array(t.episode_return_, "an episode return")},
                          {"episode_length", t.episode_length_},
                          {"recent_returns", finite_array(t.recent_returns_, "a recent return")},
                          {"recent_lengths", finite_array(t.recent_lengths_, "a recent length")},
                          {"envs", envs}};
  TensorFile f = params_to_file(L.list, flat.data());
  f.metadata["format"] = kFormat;
  f.metadata["config"] = comparable_config(t).dump();
  f.metadata["state"] = state.dump();
  write_safetensors(file, f);
}

namespace {

// A checkpoint file read and its format checked, with its metadata parsed on request.
struct CheckpointFile {
  TensorFile f;
  explicit CheckpointFile(const std::filesystem::path& file) : f(read_safetensors(file)) {
    if (!f.metadata.count("format") || f.metadata.at("format") != kFormat)
      throw fail("not a PPO checkpoint (metadata \"format\" is not \"" + std::string(kFormat) + "\")");
  }
  FormatError fail(const std::string& what) const { return FormatError(f.source + ": " + what); }
  // The observation normalizer in the "state" metadata, of obs_dim values.
  RunningNormalizer normalizer(const nlohmann::json& state, int obs_dim) const {
    RunningNormalizer n;
    try {
      if (!state.is_object()) throw fail("metadata 'state' is not an object");
      n = RunningNormalizer::from_json(state.at("normalizer"), f.source);
    } catch (const nlohmann::json::exception& e) {
      throw fail(std::string("state: ") + e.what());
    }
    if (n.dim() != obs_dim)
      throw fail("state: the observation normalizer has " + std::to_string(n.dim()) + " values, not " +
                 std::to_string(obs_dim));
    return n;
  }
};

}  // namespace

int warm_start_from_ppo_checkpoint(PpoTrainer& t, const std::filesystem::path& file) {
  const CheckpointFile c(file);
  const nlohmann::json config = c.f.meta_json("config"), state = c.f.meta_json("state");
  const nlohmann::json expected = comparable_config(t);
  for (const char* key : {"obs_dim", "act_dim", "actor_hidden", "critic_hidden"})
    if (!config.is_object() || !config.contains(key) || config[key] != expected[key])
      throw c.fail(std::string("its network differs: ") + key + " " +
                   (config.is_object() && config.contains(key) ? config[key].dump() : "missing") + ", this run's " +
                   expected[key].dump());
  const ParamList& list = t.model().layout().params;
  std::vector<float> params(list.total());
  for (const auto& tensor : list.tensors()) {
    const float* data = c.f.data(tensor.name, tensor.shape);
    for (size_t i = 0; i < tensor.count; ++i)
      if (!std::isfinite(data[i])) throw c.fail("tensor '" + tensor.name + "' holds a non-finite weight");
    std::copy_n(data, tensor.count, params.begin() + static_cast<std::ptrdiff_t>(tensor.offset));
  }
  const RunningNormalizer normalizer = c.normalizer(state, t.model().config().obs_dim);
  int iteration = 0;
  try {
    iteration = state.at("iteration").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw c.fail(std::string("state: ") + e.what());
  }
  t.model_.params() = params;
  t.normalizer_ = normalizer;
  return iteration;
}

void load_ppo_checkpoint(PpoTrainer& t, const std::filesystem::path& file) {
  const CheckpointFile c(file);
  const nlohmann::json config = c.f.meta_json("config");
  const nlohmann::json expected = comparable_config(t);
  if (config != expected) {
    std::string key = "?";
    if (config.is_object())
      for (const auto& [k, v] : expected.items())
        if (!config.contains(k) || config[k] != v) {
          key = k;
          break;
        }
    throw c.fail("written by a run with another configuration (first difference: \"" + key + "\")");
  }

  const CheckpointLayout L = checkpoint_layout(t);
  std::vector<float> flat(L.list.total());
  params_from_file(L.list, c.f, flat.data());  // presence and shape of every tensor, no foreign ones

  const nlohmann::json state = c.f.meta_json("state");
  const int N = t.config().num_envs;
  const size_t P = t.model().params().size();
  std::vector<uint64_t> action_rngs, episodes_started;
  std::vector<double> episode_return, recent_returns, recent_lengths;
  std::vector<int> episode_length;
  int iteration = 0, adam_steps = 0;
  long long env_steps = 0;
  double learning_rate = 0;
  uint64_t shuffle_rng = 0;
  try {
    if (!state.is_object()) throw c.fail("metadata 'state' is not an object");
    iteration = state.at("iteration").get<int>();
    env_steps = state.at("env_steps").get<long long>();
    learning_rate = state.at("learning_rate").get<double>();
    adam_steps = state.at("adam_steps").get<int>();
    shuffle_rng = state.at("shuffle_rng").get<uint64_t>();
    action_rngs = state.at("action_rngs").get<std::vector<uint64_t>>();
    episodes_started = state.at("episodes_started").get<std::vector<uint64_t>>();
    episode_return = state.at("episode_return").get<std::vector<double>>();
    episode_length = state.at("episode_length").get<std::vector<int>>();
    recent_returns = state.at("recent_returns").get<std::vector<double>>();
    recent_lengths = state.at("recent_lengths").get<std::vector<double>>();
  } catch (const nlohmann::json::exception& e) {
    throw c.fail(std::string("state: ") + e.what());
  }
  if (iteration < 0 || env_steps < 0 || adam_steps < 0 || !(learning_rate > 0))
    throw c.fail("state: negative iteration, step count or learning rate");
  if (action_rngs.size() != static_cast<size_t>(N) || episodes_started.size() != static_cast<size_t>(N) ||
      episode_return.size() != static_cast<size_t>(N) || episode_length.size() != static_cast<size_t>(N))
    throw c.fail("state: per-env entries are not " + std::to_string(N) + " long");
  if (recent_returns.size() != recent_lengths.size())
    throw c.fail("state: recent_returns and recent_lengths differ in length");
  const RunningNormalizer normalizer = c.normalizer(state, t.model().config().obs_dim);
  if (!state.contains("envs") || !state["envs"].is_array() || state["envs"].size() != static_cast<size_t>(N))
    throw c.fail("state: 'envs' must hold " + std::to_string(N) + " env states");

  // Commit: everything checked above, the envs last.
  std::copy_n(flat.begin(), P, t.model_.params().begin());
  t.ppo_.optimizer().restore(std::vector<float>(flat.begin() + L.exp_avg, flat.begin() + L.exp_avg + P),
                             std::vector<float>(flat.begin() + L.exp_avg_sq, flat.begin() + L.exp_avg_sq + P),
                             adam_steps);
  t.ppo_.set_learning_rate(learning_rate);
  t.ppo_.shuffle_rng().set_state(shuffle_rng);
  std::copy_n(flat.begin() + L.observation, t.obs_.size(), t.obs_.begin());
  for (int e = 0; e < N; ++e) t.action_rngs_[e].set_state(action_rngs[e]);
  t.episodes_started_ = episodes_started;
  t.episode_return_ = episode_return;
  t.episode_length_ = episode_length;
  t.recent_returns_.assign(recent_returns.begin(), recent_returns.end());
  t.recent_lengths_.assign(recent_lengths.begin(), recent_lengths.end());
  t.normalizer_ = normalizer;
  t.iteration_ = iteration;
  t.env_steps_ = env_steps;
  for (int e = 0; e < N; ++e) {
    try {
      t.envs_[e]->load_state(state["envs"][e]);
    } catch (const std::exception& ex) {
      throw c.fail("env " + std::to_string(e) + " refused its state: " + ex.what());
    }
  }
}

}  // namespace set
