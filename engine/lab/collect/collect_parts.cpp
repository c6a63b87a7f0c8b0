#include "engine/lab/collect/collect_parts.h"

#include <fstream>
#include <map>

#include "common/json_text.h"
#include "common/provenance.h"
#include "estimator/io/npy.h"

namespace set {

namespace fs = std::filesystem;

namespace {

// The float arrays of a part, each with its width.
struct FloatArray {
  const char* name;
  int64_t cols;
  std::vector<float> EpisodeRecording::*rows;
};

std::vector<FloatArray> float_arrays(int imu_cols) {
  return {{"obs", kObsDim, &EpisodeRecording::obs},
          {"priv", kPrivDim, &EpisodeRecording::priv},
          {"estimate", kPrivDim, &EpisodeRecording::estimate},
          {"time", 1, &EpisodeRecording::time},
          {"command", 4, &EpisodeRecording::command},
          {"contacts", 4, &EpisodeRecording::contacts},
          {"imu", imu_cols, nullptr},
          {"stance_phase", kNumLegs, nullptr}};
}

// The recording's rows of a (const for a const recording).
template <class Recording>
auto& array_of(Recording& r, const FloatArray& a) {
  if (a.rows) return r.*a.rows;
  return std::string(a.name) == "imu" ? r.imu.imu : r.imu.stance_phase;
}

nlohmann::json episode_json(const EpisodeRecording& r) {
  return {{"index", r.index},
          {"task", r.task},
          {"seed", r.seed},
          {"rows", r.rows},
          {"planned_rows", r.planned_rows},
          {"fell", r.fell},
          {"fell_at", r.fell_at},
          {"diverged", r.diverged},
          {"estimator_fault", r.estimator_fault},
          {"reset_triggers", r.reset_triggers},
          {"false_resets", r.false_resets},
          {"pushes", r.pushes},
          {"skills", r.skills},
          {"skill_requests", r.skill_requests},
          {"skills_accepted", r.skills_accepted},
          {"tracking_sq", r.tracking_sq},
          {"tracking_count", r.tracking_count},
          {"estimate_sq", r.estimate_sq},
          {"imu_samples_per_row", r.imu.samples_per_row},
          {"imu_dt", r.imu.dt}};
}

EpisodeRecording episode_from_json(const nlohmann::json& j) {
  EpisodeRecording r;
  r.index = j.at("index");
  r.task = j.at("task");
  r.seed = j.at("seed");
  r.rows = j.at("rows");
  r.planned_rows = j.at("planned_rows");
  r.fell = j.at("fell");
  r.fell_at = j.at("fell_at");
  r.diverged = j.at("diverged");
  r.estimator_fault = j.at("estimator_fault");
  r.reset_triggers = j.at("reset_triggers");
  r.false_resets = j.at("false_resets");
  r.pushes = j.at("pushes");
  r.skills = j.at("skills");
  r.skill_requests = j.at("skill_requests");
  r.skills_accepted = j.at("skills_accepted");
  r.tracking_sq = j.at("tracking_sq");
  r.tracking_count = j.at("tracking_count");
  r.estimate_sq = j.at("estimate_sq");
  r.imu.samples_per_row = j.at("imu_samples_per_row");
  r.imu.dt = j.at("imu_dt");
  if (r.rows < 0 || r.imu.samples_per_row < 0 || r.imu.samples_per_row > 1000)
    throw std::out_of_range("rows or imu_samples_per_row out of range");
  return r;
}

}  // namespace

nlohmann::json collect_manifest(const CollectOptions& options, const fs::path& root) {
  return {{"command", "collect"},
          {"task", options.task},
          {"episodes", options.episodes},
          {"seed", options.seed},
          {"seconds", options.seconds},
          {"driver", options.driver},
          {"start", options.stand_up ? "stand_up" : "locomotion"},
          {"configs", config_file_hashes(root)},
          {"collect_config", fnv1a_hex(hash_file(root / "configs" / "collect.json"))}};
}

void write_collect_part(const fs::path& dir, const CollectOptions& options,
                        const std::vector<EpisodeRecording>& recordings, double seconds, const fs::path& root) {
  std::error_code ec;
  fs::create_directory(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the part's folder: " + ec.message());
  nlohmann::json episodes = nlohmann::json::array();
  int64_t rows = 0;
  int imu_cols = 1;
  for (const auto& r : recordings) {
    episodes.push_back(episode_json(r));
    rows += r.rows;
    if (r.rows > 0) imu_cols = 1 + 6 * r.imu.samples_per_row;
  }
  for (const auto& a : float_arrays(imu_cols)) {
    std::vector<float> all;
    for (const auto& r : recordings) {
      const auto& values = array_of(r, a);
      if (static_cast<int64_t>(values.size()) != r.rows * a.cols)
        throw std::logic_error(std::string("collect part: episode's ") + a.name + " has the wrong size");
      all.insert(all.end(), values.begin(), values.end());
    }
    write_npy(dir / (std::string(a.name) + ".npy"), all.data(), rows, a.cols);
  }
  std::vector<int64_t> state;
  for (const auto& r : recordings) state.insert(state.end(), r.state.begin(), r.state.end());
  write_npy(dir / "state.npy", state);
  std::ofstream(dir / "episodes.json") << episodes.dump(1) << "\n";
  write_part_manifest(dir / "part.json", collect_manifest(options, root), options.shard, root,
                      {{"threads", options.threads}, {"wall_seconds", seconds}});
}

CollectOptions collect_options_of(const Parts& parts, const fs::path& root) {
  const nlohmann::json& m = parts.manifest;
  CollectOptions options = collect_options(root);
  try {
    options.task = m.at("task");
    options.episodes = m.at("episodes");
    options.seed = m.at("seed");
    options.seconds = m.at("seconds");
    options.driver = m.at("driver");
    options.stand_up = m.at("start") == "stand_up";
  } catch (const nlohmann::json::exception& e) {
    throw PartError(parts.paths[0].string() + ": its manifest is not collect's: " + e.what());
  }
  check_parts_made_here(parts, collect_manifest(options, root), root);
  return options;
}

std::vector<EpisodeRecording> read_collect_parts(const Parts& parts, const CollectOptions& options) {
  std::map<int, EpisodeRecording> by_index;
  for (const auto& dir : parts.paths) {
    const auto refuse = [&](const std::string& why) { throw PartError(dir.string() + ": " + why); };
    std::vector<EpisodeRecording> recordings;
    std::ifstream in(dir / "episodes.json");
    if (!in) refuse("cannot read episodes.json");
    int64_t rows = 0;
    try {
      for (const auto& e : parse_json(in)) {
        recordings.push_back(episode_from_json(e));
        rows += recordings.back().rows;
      }
    } catch (const std::exception& e) {
      refuse(std::string("episodes.json: ") + e.what());
    }
    int imu_cols = 1;
    for (const auto& r : recordings)
      if (r.rows > 0) imu_cols = 1 + 6 * r.imu.samples_per_row;
    try {
      for (const auto& a : float_arrays(imu_cols)) {
        const NpyMatrix m = read_npy_matrix(dir / (std::string(a.name) + ".npy"), a.cols);
        if (m.rows != rows) refuse(std::string(a.name) + ".npy has " + std::to_string(m.rows) + " rows, episodes.json " + std::to_string(rows));
        int64_t at = 0;
        for (auto& r : recordings) {
          array_of(r, a).assign(m.values.begin() + at * a.cols, m.values.begin() + (at + r.rows) * a.cols);
          at += r.rows;
        }
      }
      const std::vector<int64_t> state = read_npy_int64(dir / "state.npy");
      if (static_cast<int64_t>(state.size()) != rows) refuse("state.npy's length is not the rows of episodes.json");
      int64_t at = 0;
      for (auto& r : recordings) {
        r.state.assign(state.begin() + at, state.begin() + at + r.rows);
        at += r.rows;
      }
    } catch (const FormatError& e) {
      refuse(e.what());
    }
    for (auto& r : recordings) {
      if (r.index < 0 || r.index >= options.episodes) refuse("episode " + std::to_string(r.index) + " is not in the run");
      if (by_index.count(r.index)) refuse("episode " + std::to_string(r.index) + " is there twice");
      by_index.emplace(r.index, std::move(r));
    }
  }
  std::vector<EpisodeRecording> all;
  for (int i = 0; i < options.episodes; ++i) {
    auto it = by_index.find(i);
    if (it == by_index.end()) throw PartError("episode " + std::to_string(i) + " is in none of the parts");
    all.push_back(std::move(it->second));
  }
  return all;
}

}  // namespace set
