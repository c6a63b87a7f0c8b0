#include "engine/lab/training/training_data.h"

#include <stdexcept>

#include "common/provenance.h"

namespace set {

nlohmann::json DatasetSource::to_json() const {
  return {{"dir", dir.generic_string()}, {"hash", hash},           {"policy_config_hash", policy_config_hash},
          {"git_revision", git_revision}, {"task", task},           {"driver", driver},
          {"episodes", episodes},         {"rows", rows}};
}

std::string TrainingSources::policy_config_hash() const {
  std::string hash;
  for (const auto& s : sources) {
    if (s.policy_config_hash.empty()) continue;
    if (hash.empty()) hash = s.policy_config_hash;
    else if (hash != s.policy_config_hash) return "mixed";
  }
  return hash;
}

namespace {

std::string meta_string(const nlohmann::json& meta, const char* key) {
  auto it = meta.find(key);
  return it != meta.end() && it->is_string() ? it->get<std::string>() : std::string();
}

}  // namespace

TrainingData load_training_data(const std::vector<std::filesystem::path>& dirs) {
  if (dirs.empty()) throw std::invalid_argument("no dataset given");
  TrainingData out;
  Dataset& all = out.dataset;
  for (size_t i = 0; i < dirs.size(); ++i) {
    Dataset d = load_dataset(dirs[i]);
    DatasetSource s;
    s.dir = dirs[i];
    s.hash = dataset_hash(dirs[i]);
    s.policy_config_hash = meta_string(d.meta, "policy_config_hash");
    s.git_revision = meta_string(d.meta, "git_revision");
    s.task = meta_string(d.meta, "task");
    s.driver = meta_string(d.meta, "driver");
    s.episodes = d.episodes();
    s.rows = d.rows();
    if (i == 0) {
      all.obs_dim = d.obs_dim;
      all.priv_dim = d.priv_dim;
    } else if (d.obs_dim != all.obs_dim || d.priv_dim != all.priv_dim) {
      throw FormatError(dirs[i].string() + ": obs_dim " + std::to_string(d.obs_dim) + ", priv_dim " +
                        std::to_string(d.priv_dim) + " differ from " + dirs[0].string() + " (" +
                        std::to_string(all.obs_dim) + ", " + std::to_string(all.priv_dim) + ")");
    }
    const int64_t offset = all.rows();
    for (int64_t start : d.episode_start) all.episode_start.push_back(start + offset);
    all.episode_tasks.insert(all.episode_tasks.end(), d.episode_tasks.begin(), d.episode_tasks.end());
    all.obs.insert(all.obs.end(), d.obs.begin(), d.obs.end());
    all.priv.insert(all.priv.end(), d.priv.begin(), d.priv.end());
    out.sources.push_back(std::move(s));
  }
  nlohmann::json sources = nlohmann::json::array();
  for (const auto& s : out.sources) sources.push_back(s.to_json());
  all.meta = {{"sources", sources}};
  all.validate("training data");
  return out;
}

DiskTrainingData open_training_data(const std::vector<std::filesystem::path>& dirs) {
  if (dirs.empty()) throw std::invalid_argument("no dataset given");
  DiskTrainingData out;
  for (const auto& dir : dirs) {
    const int episodes_before = out.dataset.episodes();
    const int64_t rows_before = out.dataset.rows();
    const nlohmann::json meta = out.dataset.append(dir);
    DatasetSource s;
    s.dir = dir;
    s.hash = dataset_hash(dir);
    s.policy_config_hash = meta_string(meta, "policy_config_hash");
    s.git_revision = meta_string(meta, "git_revision");
    s.task = meta_string(meta, "task");
    s.driver = meta_string(meta, "driver");
    s.episodes = out.dataset.episodes() - episodes_before;
    s.rows = out.dataset.rows() - rows_before;
    out.sources.push_back(std::move(s));
  }
  return out;
}

}  // namespace set
