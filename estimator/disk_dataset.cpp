#include "estimator/disk_dataset.h"

#include <algorithm>
#include <fstream>

#include "estimator/dataset.h"
#include "estimator/io/npy.h"

namespace set {

nlohmann::json read_dataset_meta_scalars(const std::filesystem::path& dir, const std::vector<std::string>& keep) {
  const auto file = dir / "meta.json";
  std::ifstream in(file);
  if (!in) throw FormatError(file.string() + ": missing (every dataset has a meta.json)");
  std::string key;
  const auto skip_lists = [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::key && depth == 1) key = parsed.get<std::string>();
    if ((event == Event::object_start || event == Event::array_start) && depth == 1)
      return std::find(keep.begin(), keep.end(), key) != keep.end();
    return true;
  };
  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(in, skip_lists);
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(file.string() + ": " + e.what());
  }
  if (!meta.is_object()) throw FormatError(file.string() + ": must be a JSON object");
  for (auto it = meta.begin(); it != meta.end();) it = it->is_discarded() ? meta.erase(it) : std::next(it);
  return meta;
}

nlohmann::json DiskDataset::append(const std::filesystem::path& dir) {
  const std::string where = dir.string();
  const auto meta_file = (dir / "meta.json").string();
  if (!std::filesystem::is_directory(dir)) throw FormatError(where + ": dataset directory does not exist");
  nlohmann::json meta = read_dataset_meta_scalars(dir, {"episode_tasks"});
  int obs_width = 0, priv_width = 0;
  int64_t meta_rows = 0;
  std::vector<std::string> tasks;
  try {
    for (const char* k : {"obs_dim", "priv_dim", "rows", "episode_tasks"})
      if (!meta.contains(k)) throw FormatError(meta_file + ": key \"" + k + "\" is missing");
    obs_width = meta.at("obs_dim").get<int>();
    priv_width = meta.at("priv_dim").get<int>();
    meta_rows = meta.at("rows").get<int64_t>();
    tasks = meta.at("episode_tasks").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(meta_file + ": " + e.what());
  }
  meta.erase("episode_tasks");
  if (obs_width <= 0 || obs_width > 4096 || priv_width <= 0 || priv_width > 4096)
    throw FormatError(meta_file + ": obs_dim and priv_dim must be in [1, 4096]");
  if (!parts_.empty() && (obs_width != obs_dim || priv_width != priv_dim))
    throw FormatError(where + ": obs_dim " + std::to_string(obs_width) + ", priv_dim " + std::to_string(priv_width) +
                      " differ from the datasets before it (" + std::to_string(obs_dim) + ", " +
                      std::to_string(priv_dim) + ")");
  Part part{NpyRowReader(dir / "obs.npy", obs_width), NpyRowReader(dir / "priv.npy", priv_width), rows_};
  for (const NpyRowReader* r : {&part.obs, &part.priv})
    if (r->descr() != "<f4" && r->descr() != "<f8")
      throw FormatError(r->file().string() + ": dtype '" + r->descr() +
                        "', expected float32 ('<f4') or float64 ('<f8')");
  if (part.obs.rows() != part.priv.rows())
    throw FormatError(where + ": obs.npy has " + std::to_string(part.obs.rows()) + " rows but priv.npy has " +
                      std::to_string(part.priv.rows()));
  if (meta_rows != part.obs.rows())
    throw FormatError(where + ": meta.json says " + std::to_string(meta_rows) + " rows, obs.npy has " +
                      std::to_string(part.obs.rows()));
  const std::vector<int64_t> starts = read_npy_int64(dir / "episode_start.npy");
  check_episode_index((dir / "episode_start.npy").string(), starts, tasks.size(), part.obs.rows());
  obs_dim = obs_width;
  priv_dim = priv_width;
  for (int64_t s : starts) episode_start.push_back(s + rows_);
  episode_tasks.insert(episode_tasks.end(), tasks.begin(), tasks.end());
  rows_ += part.obs.rows();
  parts_.push_back(std::move(part));
  return meta;
}

void DiskDataset::read_rows(int64_t first, int64_t count, float* obs, float* priv) const {
  if (first < 0 || count < 0 || first + count > rows_)
    throw FormatError("dataset: rows [" + std::to_string(first) + ", " + std::to_string(first + count) +
                      ") are outside its " + std::to_string(rows_) + " rows");
  while (count > 0) {
    const auto it = std::upper_bound(parts_.begin(), parts_.end(), first,
                                     [](int64_t row, const Part& p) { return row < p.first_row; });
    const Part& p = *std::prev(it);
    const int64_t at = first - p.first_row, n = std::min(count, p.obs.rows() - at);
    if (obs) {
      p.obs.read_floats(at, n, obs);
      obs += n * obs_dim;
    }
    if (priv) {
      p.priv.read_floats(at, n, priv);
      priv += n * priv_dim;
    }
    first += n;
    count -= n;
  }
}

}  // namespace set
