#include "estimator/dataset.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "common/json_text.h"
#include "common/random.h"
#include "estimator/io/npy.h"

namespace set {

void Dataset::validate(const std::string& where) const {
  auto fail = [&](const std::string& what) { return FormatError(where + ": " + what); };
  if (obs_dim <= 0 || priv_dim <= 0) throw fail("obs_dim and priv_dim must be positive");
  if (obs.size() % obs_dim != 0) throw fail("obs size is not a multiple of obs_dim");
  if (static_cast<int64_t>(priv.size()) != rows() * priv_dim)
    throw fail("obs has " + std::to_string(rows()) + " rows but priv has " + std::to_string(priv.size() / priv_dim));
  check_episode_index(where, episode_start, episode_tasks.size(), rows());
}

void check_episode_index(const std::string& where, const std::vector<int64_t>& starts, size_t tasks, int64_t rows) {
  auto fail = [&](const std::string& what) { return FormatError(where + ": " + what); };
  if (rows > 0 && (starts.empty() || starts[0] != 0)) throw fail("episode_start must begin with 0");
  for (size_t e = 1; e < starts.size(); ++e)
    if (starts[e] <= starts[e - 1] || starts[e] >= rows)
      throw fail("episode_start[" + std::to_string(e) + "] = " + std::to_string(starts[e]) +
                 " is not increasing inside [1, rows)");
  if (tasks != starts.size())
    throw fail(std::to_string(starts.size()) + " episodes but " + std::to_string(tasks) + " entries in episode_tasks");
}

void Dataset::read_rows(int64_t first, int64_t count, float* obs_out, float* priv_out) const {
  if (first < 0 || count < 0 || first + count > rows())
    throw FormatError("dataset: rows [" + std::to_string(first) + ", " + std::to_string(first + count) +
                      ") are outside its " + std::to_string(rows()) + " rows");
  if (obs_out) std::copy_n(obs.data() + first * obs_dim, count * obs_dim, obs_out);
  if (priv_out) std::copy_n(priv.data() + first * priv_dim, count * priv_dim, priv_out);
}

Dataset load_dataset(const std::filesystem::path& dir) {
  const std::string where = dir.string();
  if (!std::filesystem::is_directory(dir)) throw FormatError(where + ": dataset directory does not exist");
  Dataset d;
  const auto meta_file = dir / "meta.json";
  std::ifstream in(meta_file);
  if (!in) throw FormatError(meta_file.string() + ": missing (every dataset has a meta.json)");
  try {
    d.meta = parse_json(in);
    if (!d.meta.is_object()) throw FormatError(meta_file.string() + ": must be a JSON object");
    for (const char* key : {"obs_dim", "priv_dim", "rows", "episode_tasks"})
      if (!d.meta.contains(key)) throw FormatError(meta_file.string() + ": key \"" + key + "\" is missing");
    d.obs_dim = d.meta.at("obs_dim").get<int>();
    d.priv_dim = d.meta.at("priv_dim").get<int>();
    d.episode_tasks = d.meta.at("episode_tasks").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(meta_file.string() + ": " + e.what());
  }
  if (d.obs_dim <= 0 || d.obs_dim > 4096 || d.priv_dim <= 0 || d.priv_dim > 4096)
    throw FormatError(meta_file.string() + ": obs_dim and priv_dim must be in [1, 4096]");
  NpyMatrix obs = read_npy_matrix(dir / "obs.npy", d.obs_dim);
  NpyMatrix priv = read_npy_matrix(dir / "priv.npy", d.priv_dim);
  d.obs = std::move(obs.values);
  d.priv = std::move(priv.values);
  d.episode_start = read_npy_int64(dir / "episode_start.npy");
  int64_t meta_rows = 0;
  try {
    meta_rows = d.meta.at("rows").get<int64_t>();
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(meta_file.string() + ": key \"rows\": " + e.what());
  }
  if (meta_rows != obs.rows)
    throw FormatError(where + ": meta.json says " + std::to_string(meta_rows) + " rows, obs.npy has " +
                      std::to_string(obs.rows));
  d.validate(where);
  return d;
}

void write_dataset_meta(const std::filesystem::path& dir, nlohmann::json meta, int obs_dim, int priv_dim, int64_t rows,
                        const std::vector<std::string>& episode_tasks) {
  meta["obs_dim"] = obs_dim;
  meta["priv_dim"] = priv_dim;
  meta["rows"] = rows;
  meta["episode_tasks"] = episode_tasks;
  std::ofstream out(dir / "meta.json");
  out << meta.dump(2) << "\n";
  if (!out) throw FormatError((dir / "meta.json").string() + ": write failed");
}

void save_dataset(const std::filesystem::path& dir, const Dataset& data) {
  data.validate(dir.string());
  std::filesystem::create_directories(dir);
  write_npy(dir / "obs.npy", data.obs.data(), data.rows(), data.obs_dim);
  write_npy(dir / "priv.npy", data.priv.data(), data.rows(), data.priv_dim);
  write_npy(dir / "episode_start.npy", data.episode_start);
  write_dataset_meta(dir, data.meta, data.obs_dim, data.priv_dim, data.rows(), data.episode_tasks);
}

DatasetSplit split_by_episode(const DatasetRows& data, double val_fraction, double test_fraction, uint64_t seed) {
  const int n = data.episodes();
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  Rng rng(derive_seed("dataset-split", seed, 0));
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.index(i + 1)]);
  auto count = [&](double fraction) {
    int k = static_cast<int>(std::lround(fraction * n));
    if (fraction > 0 && k == 0 && n >= 3) k = 1;
    return k;
  };
  int n_test = count(test_fraction), n_val = count(val_fraction);
  while (n_test + n_val >= n && (n_test > 0 || n_val > 0)) (n_test >= n_val ? n_test : n_val)--;
  DatasetSplit s;
  for (int i = 0; i < n; ++i) {
    if (i < n_test) s.test.push_back(order[i]);
    else if (i < n_test + n_val) s.val.push_back(order[i]);
    else s.train.push_back(order[i]);
  }
  return s;
}

nlohmann::json Normalization::to_json() const {
  nlohmann::json j = {{"obs_mean", obs_mean}, {"obs_std", obs_std}, {"priv_mean", priv_mean}, {"priv_std", priv_std}};
  if (!ignored_obs.empty()) j["ignored_obs"] = ignored_obs;
  return j;
}

Normalization Normalization::from_json(const nlohmann::json& j, int obs_dim, int priv_dim, const std::string& where) {
  Normalization n;
  auto get = [&](const char* key, int dim) {
    if (!j.is_object() || !j.contains(key)) throw FormatError(where + ": normalization key '" + key + "' is missing");
    std::vector<float> v;
    try {
      v = j.at(key).get<std::vector<float>>();
    } catch (const nlohmann::json::exception& e) {
      throw FormatError(where + ": normalization key '" + key + "': " + e.what());
    }
    if (static_cast<int>(v.size()) != dim)
      throw FormatError(where + ": normalization '" + key + "' has " + std::to_string(v.size()) +
                        " entries, expected " + std::to_string(dim));
    return v;
  };
  n.obs_mean = get("obs_mean", obs_dim);
  n.obs_std = get("obs_std", obs_dim);
  n.priv_mean = get("priv_mean", priv_dim);
  n.priv_std = get("priv_std", priv_dim);
  for (float s : n.obs_std)
    if (!(s > 0)) throw FormatError(where + ": normalization obs_std must be positive");
  for (float s : n.priv_std)
    if (!(s > 0)) throw FormatError(where + ": normalization priv_std must be positive");
  if (j.contains("ignored_obs")) {
    try {
      n.ignored_obs = j.at("ignored_obs").get<std::vector<int>>();
    } catch (const nlohmann::json::exception& e) {
      throw FormatError(where + ": normalization key 'ignored_obs': " + e.what());
    }
    for (int k : n.ignored_obs)
      if (k < 0 || k >= obs_dim)
        throw FormatError(where + ": normalization 'ignored_obs' holds " + std::to_string(k) + ", outside 0.." +
                          std::to_string(obs_dim - 1));
  }
  return n;
}

Normalization compute_normalization(const DatasetRows& data, const std::vector<int>& episodes) {
  const int od = data.obs_dim, pd = data.priv_dim;
  constexpr int64_t kBlock = 4096;  // rows read at a time
  std::vector<float> obs, priv;
  // Calls f(obs_row, priv_row) for every row of the episodes, in order.
  auto each_row = [&](auto&& f) {
    for (int e : episodes)
      for (int64_t r = data.episode_begin(e); r < data.episode_end(e); r += kBlock) {
        const int64_t n = std::min(kBlock, data.episode_end(e) - r);
        obs.resize(static_cast<size_t>(n * od));
        priv.resize(static_cast<size_t>(n * pd));
        data.read_rows(r, n, obs.data(), priv.data());
        for (int64_t i = 0; i < n; ++i) f(&obs[i * od], &priv[i * pd]);
      }
  };
  std::vector<double> obs_sum(od, 0.0), obs_sum2(od, 0.0), priv_sum(pd, 0.0), priv_sum2(pd, 0.0);
  int64_t count = 0;
  each_row([&](const float* o, const float* p) {
    for (int k = 0; k < od; ++k) obs_sum[k] += o[k];
    for (int k = 0; k < pd; ++k) priv_sum[k] += p[k];
    ++count;
  });
  Normalization n;
  n.obs_mean.assign(od, 0.f);
  n.obs_std.assign(od, 1.f);
  n.priv_mean.assign(pd, 0.f);
  n.priv_std.assign(pd, 1.f);
  if (count == 0) return n;
  each_row([&](const float* o, const float* p) {  // two passes: no cancellation for large offsets such as h
    for (int k = 0; k < od; ++k) {
      const double d = o[k] - obs_sum[k] / count;
      obs_sum2[k] += d * d;
    }
    for (int k = 0; k < pd; ++k) {
      const double d = p[k] - priv_sum[k] / count;
      priv_sum2[k] += d * d;
    }
  });
  auto finish = [&](const std::vector<double>& sum, const std::vector<double>& sum2, std::vector<float>& mean,
                    std::vector<float>& stdev) {
    for (size_t k = 0; k < sum.size(); ++k) {
      mean[k] = static_cast<float>(sum[k] / count);
      const double s = std::sqrt(sum2[k] / count);
      stdev[k] = s < 1e-6 ? 1.f : static_cast<float>(s);
    }
  };
  finish(obs_sum, obs_sum2, n.obs_mean, n.obs_std);
  finish(priv_sum, priv_sum2, n.priv_mean, n.priv_std);
  return n;
}

}  // namespace set
