#pragma once
// An estimator's errors on recorded episodes, one record per episode, over the whole episode and
// over its skill rows (the rows whose policy state is Skill, from a dataset's state.npy), in the
// mode offline_estimates runs it: autoregressive (the shadow score on truth-driven data) or
// teacher-forced. Per-episode sums are what the paired bootstrap resamples.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "engine/lab/evaluation/trial_log.h"
#include "engine/lab/training/offline_eval.h"

namespace set {

struct EpisodeErrors {
  SquaredErrors whole, window;
};

// in_skill: one flag per dataset row, or empty (then no row is a skill row).
std::vector<EpisodeErrors> episode_errors(Estimator& estimator, const DatasetRows& data,
                                          const std::vector<int>& episodes, FeedbackMode mode,
                                          const std::vector<bool>& in_skill);

// The skill flags of the rows of the datasets, concatenated in order (state.npy == Skill); empty
// when a dataset has no state.npy. Throws FormatError when a state.npy's rows differ from its
// dataset's.
std::vector<bool> skill_rows(const std::vector<std::filesystem::path>& dirs, const std::vector<int64_t>& rows_per_dir);

// The whole and window sums of each record.
std::vector<SquaredErrors> whole_errors(const std::vector<EpisodeErrors>& episodes);
std::vector<SquaredErrors> window_errors(const std::vector<EpisodeErrors>& episodes);

// {"sum": [h, vx, vy, vz], "ticks": n}; from_json throws nlohmann's errors on another shape.
nlohmann::json squared_errors_json(const SquaredErrors& e);
SquaredErrors squared_errors_from_json(const nlohmann::json& j);
nlohmann::json episode_errors_json(const std::vector<EpisodeErrors>& episodes);
std::vector<EpisodeErrors> episode_errors_from_json(const nlohmann::json& j);

}  // namespace set
