#pragma once
// The cross-entropy method one iteration at a time, with its whole state in a checkpoint file, so
// that a run resumed from any iteration's checkpoint gives the same bits as one run through. Each
// iteration draws its candidates from its own seed (derive_seed("cem-search", seed, iteration));
// candidate 0 is the current mean. Deterministic whatever the thread count.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "engine/lab/tuning/cem.h"

namespace set {

struct CemState {
  int iteration = 0;  // iterations done
  std::vector<double> mean, stddev;
  std::vector<double> best;  // the best candidate seen, by its own iteration's score
  double best_score = -1e300;
  std::vector<CemIteration> history;
};

// The objective scores candidate c of iteration it (candidates of one iteration may share their
// random rollouts).
using CemSearchObjective = std::function<double(const std::vector<double>& x, int iteration, int candidate)>;

// Draws options.population candidates around state.mean within bounds, scores them on
// options.threads threads, refits mean and stddev to the elites and returns the next state.
CemState cem_search_step(CemState state, const std::vector<std::array<double, 2>>& bounds,
                         const CemSearchObjective& objective, const CemOptions& options);

// The state and the run's description (meta: whatever must match on resume), doubles exactly.
void save_cem_state(const CemState& state, const nlohmann::json& meta, const std::filesystem::path& file);
// Throws std::runtime_error naming the file where it is missing, unreadable or not a checkpoint.
CemState load_cem_state(const std::filesystem::path& file, nlohmann::json* meta);

}  // namespace set
