#include "engine/lab/scaling/episode_errors.h"

#include "engine/policy/fsm_state.h"
#include "estimator/io/npy.h"

namespace set {

std::vector<EpisodeErrors> episode_errors(Estimator& estimator, const DatasetRows& data,
                                          const std::vector<int>& episodes, FeedbackMode mode,
                                          const std::vector<bool>& in_skill) {
  std::vector<EpisodeErrors> out;
  out.reserve(episodes.size());
  for (int e : episodes) {
    EpisodeErrors errors;
    offline_estimates(estimator, data, {e}, mode, nullptr, [&](int64_t r, const Privileged& estimate, const float* p) {
      const std::array<double, 4> t = {p[0], p[1], p[2], p[3]};
      errors.whole.add(estimate.as_array(), t);
      if (!in_skill.empty() && in_skill[r]) errors.window.add(estimate.as_array(), t);
    });
    out.push_back(errors);
  }
  return out;
}

std::vector<bool> skill_rows(const std::vector<std::filesystem::path>& dirs, const std::vector<int64_t>& rows_per_dir) {
  std::vector<bool> flags;
  for (size_t i = 0; i < dirs.size(); ++i) {
    const std::filesystem::path file = dirs[i] / "state.npy";
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) return {};
    const std::vector<int64_t> states = read_npy_int64(file);
    if (static_cast<int64_t>(states.size()) != rows_per_dir[i])
      throw FormatError(file.string() + ": " + std::to_string(states.size()) + " rows, the dataset has " +
                        std::to_string(rows_per_dir[i]));
    for (int64_t s : states) flags.push_back(s == static_cast<int64_t>(StateId::Skill));
  }
  return flags;
}

std::vector<SquaredErrors> whole_errors(const std::vector<EpisodeErrors>& episodes) {
  std::vector<SquaredErrors> out;
  for (const auto& e : episodes) out.push_back(e.whole);
  return out;
}

std::vector<SquaredErrors> window_errors(const std::vector<EpisodeErrors>& episodes) {
  std::vector<SquaredErrors> out;
  for (const auto& e : episodes) out.push_back(e.window);
  return out;
}

nlohmann::json squared_errors_json(const SquaredErrors& e) { return {{"sum", e.sum}, {"ticks", e.ticks}}; }

SquaredErrors squared_errors_from_json(const nlohmann::json& j) {
  SquaredErrors e;
  e.sum = j.at("sum").get<std::array<double, 4>>();
  e.ticks = j.at("ticks").get<int64_t>();
  return e;
}

nlohmann::json episode_errors_json(const std::vector<EpisodeErrors>& episodes) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& e : episodes)
    out.push_back({{"whole", squared_errors_json(e.whole)}, {"window", squared_errors_json(e.window)}});
  return out;
}

std::vector<EpisodeErrors> episode_errors_from_json(const nlohmann::json& j) {
  std::vector<EpisodeErrors> out;
  for (const auto& e : j)
    out.push_back({squared_errors_from_json(e.at("whole")), squared_errors_from_json(e.at("window"))});
  return out;
}

}  // namespace set
