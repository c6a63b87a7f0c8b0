#include "engine/lab/tuning/cem_search.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <stdexcept>

#include "common/parallel_for.h"
#include "common/random.h"

namespace set {

CemState cem_search_step(CemState state, const std::vector<std::array<double, 2>>& bounds,
                         const CemSearchObjective& objective, const CemOptions& options) {
  const size_t dim = state.mean.size();
  if (state.stddev.size() != dim || bounds.size() != dim)
    throw std::invalid_argument("cem_search_step: mean, stddev and bounds differ in length");
  const int it = state.iteration;
  Rng rng(derive_seed("cem-search", options.seed, static_cast<uint64_t>(it)));
  std::vector<std::vector<double>> candidates(options.population, std::vector<double>(dim));
  for (int c = 0; c < options.population; ++c)
    for (size_t i = 0; i < dim; ++i) {
      const double x = c == 0 ? state.mean[i] : state.mean[i] + state.stddev[i] * rng.normal();
      candidates[c][i] = std::clamp(x, bounds[i][0], bounds[i][1]);
    }
  std::vector<double> scores(options.population);
  parallel_for(options.population, options.threads, [&](int c) { scores[c] = objective(candidates[c], it, c); });
  std::vector<int> order(options.population);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return scores[a] > scores[b]; });
  if (scores[order[0]] > state.best_score) {
    state.best_score = scores[order[0]];
    state.best = candidates[order[0]];
  }
  const int elites = std::min(options.elites, options.population);
  CemIteration info{it, scores[order[0]], 0, state.best_score};
  for (int e = 0; e < elites; ++e) info.elite_mean += scores[order[e]] / elites;
  for (size_t i = 0; i < dim; ++i) {
    double m = 0, v = 0;
    for (int e = 0; e < elites; ++e) m += candidates[order[e]][i] / elites;
    for (int e = 0; e < elites; ++e) v += (candidates[order[e]][i] - m) * (candidates[order[e]][i] - m) / elites;
    state.mean[i] = m;
    state.stddev[i] = std::max(std::sqrt(v), options.min_std_fraction * (bounds[i][1] - bounds[i][0]));
  }
  state.history.push_back(info);
  state.iteration = it + 1;
  return state;
}

void save_cem_state(const CemState& s, const nlohmann::json& meta, const std::filesystem::path& file) {
  nlohmann::json j;
  j["format"] = "set-inspector cem checkpoint 1";
  j["meta"] = meta;
  j["iteration"] = s.iteration;
  j["mean"] = s.mean;
  j["stddev"] = s.stddev;
  j["best"] = s.best;
  j["best_score"] = s.best_score;
  nlohmann::json history = nlohmann::json::array();
  for (const CemIteration& h : s.history)
    history.push_back(
        {{"iteration", h.iteration}, {"best", h.best}, {"elite_mean", h.elite_mean}, {"best_so_far", h.best_so_far}});
  j["history"] = history;
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(file.string() + ": cannot write the checkpoint");
    out << j.dump(1) << '\n';
    if (!out) throw std::runtime_error(file.string() + ": writing the checkpoint failed");
  }
  std::filesystem::rename(tmp, file);
}

CemState load_cem_state(const std::filesystem::path& file, nlohmann::json* meta) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": no checkpoint to resume from");
  nlohmann::json j;
  try {
    in >> j;
    if (j.value("format", "") != "set-inspector cem checkpoint 1")
      throw std::runtime_error("not a cem checkpoint (format)");
    CemState s;
    s.iteration = j.at("iteration").get<int>();
    s.mean = j.at("mean").get<std::vector<double>>();
    s.stddev = j.at("stddev").get<std::vector<double>>();
    s.best = j.at("best").get<std::vector<double>>();
    s.best_score = j.at("best_score").get<double>();
    for (const auto& h : j.at("history"))
      s.history.push_back({h.at("iteration").get<int>(), h.at("best").get<double>(), h.at("elite_mean").get<double>(),
                           h.at("best_so_far").get<double>()});
    if (s.stddev.size() != s.mean.size() || (!s.best.empty() && s.best.size() != s.mean.size()))
      throw std::runtime_error("mean, stddev and best differ in length");
    if (meta) *meta = j.at("meta");
    return s;
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
}

}  // namespace set
