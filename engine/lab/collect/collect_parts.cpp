#include "engine/lab/collect/collect_parts.h"

#include <fstream>
#include <map>

#include "common/json_text.h"
#include "common/provenance.h"
#include "engine/robot/estimator_factory.h"
#include "estimator/io/npy.h"
#include "estimator/io/npy_rows.h"

namespace set {

namespace fs = std::filesystem;

namespace {

// The float arrays of a part, each with its width.
struct FloatArray {
  const char* name;
  int64_t cols;
  std::vector<float> EpisodeRecording::*values;  // nullptr: imu or stance_phase, inside ImuRows
};

// contacts (uint8) and state (uint8, 1-D) are written apart; imu and stance_phase only when recorded.
std::vector<FloatArray> float_arrays(int imu_cols, bool imu) {
  std::vector<FloatArray> arrays = {{"obs", kObsDim, &EpisodeRecording::obs},
                                    {"priv", kPrivDim, &EpisodeRecording::priv},
                                    {"estimate", kPrivDim, &EpisodeRecording::estimate},
                                    {"time", 1, &EpisodeRecording::time},
                                    {"command", 4, &EpisodeRecording::command}};
  if (imu) {
    arrays.push_back({"imu", imu_cols, nullptr});
    arrays.push_back({"stance_phase", kNumLegs, nullptr});
  }
  return arrays;
}

// The recording's rows of a (const for a const recording).
template <class Recording>
auto& array_of(Recording& r, const FloatArray& a) {
  if (a.values) return r.*a.values;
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
          {"knockdowns", r.knockdowns},
          {"skills", r.skills},
          {"skill_requests", r.skill_requests},
          {"skills_accepted", r.skills_accepted},
          {"tracking_sq", r.tracking_sq},
          {"tracking_count", r.tracking_count},
          {"estimate_sq", r.estimate_sq},
          {"imu_samples_per_row", r.imu.samples_per_row},
          {"imu_dt", r.imu.dt}};
}

// An integer field in [lo, hi]; throws std::out_of_range naming it.
int64_t integer(const nlohmann::json& j, const char* key, int64_t lo, int64_t hi) {
  const nlohmann::json& v = j.at(key);
  if (!v.is_number_integer() || v.get<int64_t>() < lo || v.get<int64_t>() > hi)
    throw std::out_of_range(std::string(key) + " is not an integer in [" + std::to_string(lo) + ", " +
                            std::to_string(hi) + "]");
  return v.get<int64_t>();
}

EpisodeRecording episode_from_json(const nlohmann::json& j) {
  EpisodeRecording r;
  r.index = static_cast<int>(integer(j, "index", 0, 1000000));
  r.task = j.at("task");
  r.seed = j.at("seed").get<uint64_t>();
  r.rows = integer(j, "rows", 0, 100000000);
  r.planned_rows = integer(j, "planned_rows", 0, 100000000);
  r.fell = j.at("fell");
  r.fell_at = j.at("fell_at");
  r.diverged = j.at("diverged");
  r.estimator_fault = j.at("estimator_fault");
  r.reset_triggers = static_cast<int>(integer(j, "reset_triggers", 0, 1000000));
  r.false_resets = static_cast<int>(integer(j, "false_resets", 0, 1000000));
  r.pushes = j.at("pushes");
  r.knockdowns = j.at("knockdowns");
  r.skills = j.at("skills");
  r.skill_requests = static_cast<int>(integer(j, "skill_requests", 0, 1000000));
  r.skills_accepted = static_cast<int>(integer(j, "skills_accepted", 0, 1000000));
  r.tracking_sq = j.at("tracking_sq");
  r.tracking_count = static_cast<long>(integer(j, "tracking_count", 0, 1000000000));
  r.estimate_sq = j.at("estimate_sq");
  r.imu.samples_per_row = static_cast<int>(integer(j, "imu_samples_per_row", 0, 1000));
  r.imu.dt = j.at("imu_dt");
  return r;
}

// The IMU width every episode of a collection shares (1 + 6 samples per row); throws
// std::invalid_argument when two episodes with rows disagree.
int64_t imu_cols_of(const std::vector<EpisodeRecording>& recordings) {
  const EpisodeRecording* first = nullptr;
  for (const auto& r : recordings) {
    if (r.rows == 0) continue;
    if (!first) first = &r;
    if (r.imu.samples_per_row != first->imu.samples_per_row || r.imu.dt != first->imu.dt)
      throw std::invalid_argument("episodes " + std::to_string(first->index) + " and " + std::to_string(r.index) +
                                  " have IMU rows of other shapes");
  }
  return first ? 1 + 6 * static_cast<int64_t>(first->imu.samples_per_row) : 1;
}

}  // namespace

nlohmann::json collect_manifest(const CollectOptions& options, const fs::path& root) {
  nlohmann::json manifest = {{"command", "collect"},
                             {"task", options.task},
                             {"episodes", options.episodes},
                             {"seed", options.seed},
                             {"seconds", options.seconds},
                             {"driver", options.driver},
                             {"start", options.stand_up ? "stand_up" : "locomotion"},
                             {"imu", options.imu},
                             {"knockdowns", options.design.knockdown_probability},
                             {"keep_falls", options.keep_falls},
                             {"configs", configs_hash(root)}};
  if (is_learned_kind(parse_estimator_name(options.driver).kind))
    manifest["driver_weights"] = fnv1a_hex(hash_file(make_estimator(options.driver, root).file));
  return manifest;
}

void write_collect_part(const fs::path& dir, const CollectOptions& options,
                        const std::vector<EpisodeRecording>& recordings, double seconds, const fs::path& root) {
  std::error_code ec;
  fs::create_directory(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the part's folder: " + ec.message());
  nlohmann::json episodes = nlohmann::json::array();
  int64_t rows = 0;
  for (const auto& r : recordings) {
    episodes.push_back(episode_json(r));
    rows += r.rows;
  }
  const int64_t imu_cols = imu_cols_of(recordings);
  for (const auto& a : float_arrays(imu_cols, options.imu)) {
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
  std::vector<float> contacts;
  for (const auto& r : recordings) {
    state.insert(state.end(), r.state.begin(), r.state.end());
    contacts.insert(contacts.end(), r.contacts.begin(), r.contacts.end());
  }
  write_npy(dir / "state.npy", state_bytes(state));
  write_npy(dir / "contacts.npy", contacts_bytes(contacts).data(), rows, 4);
  std::ofstream(dir / "episodes.json") << episodes.dump(1) << "\n";
  write_part_manifest(dir / "part.json", collect_manifest(options, root), options.shard, root,
                      {{"threads", options.threads}, {"wall_seconds", seconds}});
}

CollectOptions collect_options_of(const Parts& parts, const fs::path& root) {
  const nlohmann::json& m = parts.manifest;
  CollectOptions options = collect_options(root);
  try {
    options.task = m.at("task");
    options.episodes = static_cast<int>(integer(m, "episodes", 1, 1000000));
    options.seed = m.at("seed").get<uint64_t>();
    options.seconds = m.at("seconds");
    options.driver = m.at("driver");
    options.stand_up = m.at("start") == "stand_up";
    options.imu = m.at("imu").get<bool>();
    options.design.knockdown_probability = m.at("knockdowns").get<double>();
    options.keep_falls = m.at("keep_falls").get<bool>();
  } catch (const std::exception& e) {
    throw PartError(parts.paths[0].string() + ": its manifest is not collect's: " + e.what());
  }
  try {
    parse_estimator_name(options.driver);
  } catch (const EstimatorError& e) {
    throw PartError(parts.paths[0].string() + ": its manifest's driver: " + e.what());
  }
  check_parts_made_here(parts, collect_manifest(options, root), root);
  return options;
}

namespace {

// A part's episodes as episodes.json lists them (no rows) and their rows in all.
struct PartIndex {
  std::vector<EpisodeRecording> recordings;
  int64_t rows = 0;
};

PartIndex read_part_index(const fs::path& dir) {
  const auto refuse = [&](const std::string& why) { throw PartError(dir.string() + ": " + why); };
  PartIndex p;
  std::ifstream in(dir / "episodes.json");
  if (!in) refuse("cannot read episodes.json");
  try {
    const nlohmann::json list = parse_json(in);
    if (!list.is_array()) throw std::invalid_argument("not a list of episodes");
    for (const auto& e : list) {
      p.recordings.push_back(episode_from_json(e));
      p.rows += p.recordings.back().rows;  // at most 10^6 episodes of 10^8 rows: no overflow
    }
    imu_cols_of(p.recordings);  // one IMU width in the part
  } catch (const std::exception& e) {
    refuse(std::string("episodes.json: ") + e.what());
  }
  return p;
}

// Checks that a part's episode belongs to its shard, is not there twice and has its seed.
void check_part_episode(const fs::path& dir, const EpisodeRecording& r, int shard, int count,
                        const CollectOptions& options, const std::map<int, EpisodeRecording>& seen) {
  const auto refuse = [&](const std::string& why) { throw PartError(dir.string() + ": " + why); };
  if (r.index >= options.episodes || !Shard{shard, count}.has(r.index))
    refuse("episode " + std::to_string(r.index) + " is not one of this shard's");
  if (seen.count(r.index)) refuse("episode " + std::to_string(r.index) + " is there twice");
  if (r.seed != collect_episode_seed(options.task, options.seed, r.index))
    refuse("episode " + std::to_string(r.index) + " has another seed than the run gives it");
}

// Every episode 0..episodes-1 of by_index, in index order.
std::vector<EpisodeRecording> in_index_order(std::map<int, EpisodeRecording>& by_index, const CollectOptions& options) {
  std::vector<EpisodeRecording> all;
  for (int i = 0; i < options.episodes; ++i) {
    auto it = by_index.find(i);
    if (it == by_index.end()) throw PartError("episode " + std::to_string(i) + " is in none of the parts");
    all.push_back(std::move(it->second));
  }
  try {
    imu_cols_of(all);
  } catch (const std::invalid_argument& e) {
    throw PartError(std::string("the parts do not make one dataset: ") + e.what());
  }
  return all;
}

}  // namespace

void merge_collect_parts(const Parts& parts, const CollectOptions& options, const CollectSetup& setup,
                         DatasetWriter& writer) {
  struct Place {
    int part = 0;
    int64_t first_row = 0;  // in the part's arrays
  };
  std::map<int, EpisodeRecording> by_index;
  std::map<int, Place> places;
  std::vector<int64_t> part_rows;
  const int count = static_cast<int>(parts.paths.size());
  for (int shard = 0; shard < count; ++shard) {
    const fs::path& dir = parts.paths[shard];
    PartIndex index = read_part_index(dir);
    int64_t at = 0;
    for (auto& r : index.recordings) {
      check_part_episode(dir, r, shard, count, options, by_index);
      places[r.index] = {shard, at};
      at += r.rows;
      by_index.emplace(r.index, std::move(r));
    }
    part_rows.push_back(index.rows);
  }
  const std::vector<EpisodeRecording> all = in_index_order(by_index, options);
  const Collection index = collection_index(setup, options, all);
  const int64_t imu_cols = imu_cols_of(all);

  struct Array {
    std::string name, descr;
    int64_t cols;  // 0: a 1-D array
  };
  std::vector<Array> arrays = {{"obs", "<f4", kObsDim}, {"priv", "<f4", kPrivDim}};
  if (options.driver != "truth") arrays.push_back({"estimate", "<f4", kPrivDim});
  arrays.insert(arrays.end(), {{"time", "<f4", 1}, {"command", "<f4", 4}, {"contacts", "|u1", 4}, {"state", "|u1", 0}});
  if (options.imu) arrays.insert(arrays.end(), {{"imu", "<f4", imu_cols}, {"stance_phase", "<f4", kNumLegs}});
  try {
    std::vector<std::vector<NpyRowReader>> readers(count);  // [part][array]
    for (int p = 0; p < count; ++p)
      for (const auto& a : arrays) {
        const fs::path file = parts.paths[p] / (a.name + ".npy");
        NpyRowReader r(file, a.cols > 0 ? a.cols : 1);
        const size_t rank = r.header().shape.size(), expected_rank = a.cols > 0 ? 2 : 1;
        if (r.descr() != a.descr || rank != expected_rank)
          throw PartError(file.string() + ": a " + std::to_string(rank) + "-D '" + r.descr() +
                          "' array, collect writes " + std::to_string(expected_rank) + "-D '" + a.descr + "'");
        if (r.rows() != part_rows[p])
          throw PartError(file.string() + ": has " + std::to_string(r.rows()) + " rows, episodes.json " +
                          std::to_string(part_rows[p]));
        readers[p].push_back(std::move(r));
      }
    writer.commit_streamed(index, [&](const fs::path& tmp) {
      write_npy(tmp / "episode_start.npy", index.dataset.episode_start);
      std::vector<char> buffer;
      for (size_t k = 0; k < arrays.size(); ++k) {
        NpyRowWriter out(tmp / (arrays[k].name + ".npy"), arrays[k].descr, index.summary.rows, arrays[k].cols);
        for (const auto& r : all) {
          if (r.rows == 0) continue;
          const Place& at = places.at(r.index);
          buffer.resize(static_cast<size_t>(r.rows * out.row_bytes()));
          readers[at.part][k].read_raw(at.first_row, r.rows, buffer.data());
          out.append(buffer.data(), r.rows);
        }
        out.close();
      }
    });
  } catch (const FormatError& e) {
    throw PartError(e.what());
  }
}

}  // namespace set
