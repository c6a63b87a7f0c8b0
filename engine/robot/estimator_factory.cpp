#include "engine/robot/estimator_factory.h"

#include <algorithm>

#include "common/provenance.h"
#include "engine/robot/tasks.h"
#include "engine/robot/episode.h"
#include "estimator/io/safetensors.h"
#include "estimator/registry/registry.h"

namespace set {

namespace fs = std::filesystem;

std::vector<std::string> estimator_kinds() { return estimator_kind_names(); }

const std::vector<std::string>& weight_tasks() {
  static const std::vector<std::string> tasks = {"walk", "jump", "backflip", "sideflip", "all"};
  return tasks;
}

const std::vector<std::string>& ablation_variants() {
  static const std::vector<std::string> variants = {"walk-1e4", "walk-h1", "jump-nocmd"};
  return variants;
}

const std::vector<std::string>& policy_variants() {
  static const std::vector<std::string> variants = {"rl-walk"};
  return variants;
}

const std::vector<std::string>& weight_variants() {
  static const std::vector<std::string> variants = [] {
    std::vector<std::string> v = weight_tasks();
    v.insert(v.end(), ablation_variants().begin(), ablation_variants().end());
    v.insert(v.end(), policy_variants().begin(), policy_variants().end());
    return v;
  }();
  return variants;
}

namespace {

// Whether name is a kind of the registry made the given way.
bool made_as(const std::string& name, EstimatorKind::Made made) {
  const EstimatorKind* kind = find_estimator_kind(name);
  return kind && kind->made == made;
}

}  // namespace

bool is_builtin_estimator(const std::string& name) { return made_as(name, EstimatorKind::Made::ByEpisode); }
bool is_learned_kind(const std::string& name) { return made_as(name, EstimatorKind::Made::FromWeights); }
bool is_file_kind(const std::string& name) { return made_as(name, EstimatorKind::Made::FromFile); }

EstimatorName parse_estimator_name(const std::string& name) {
  EstimatorName n;
  const auto colon = name.find(':');
  n.kind = name.substr(0, colon);
  if (!find_estimator_kind(n.kind))
    throw EstimatorError("unknown estimator '" + name + "' (kinds: " + join(estimator_kinds()) +
                         "; learned ones take a task variant, e.g. set:walk)");
  if (colon == std::string::npos) {
    if (is_learned_kind(n.kind)) {
      n.task = "all";
      n.bare = true;
    }
    if (is_file_kind(n.kind)) throw EstimatorError("estimator '" + n.kind + "' needs its file: " + n.kind + ":MODULE.pt");
    return n;
  }
  n.task = name.substr(colon + 1);
  if (is_file_kind(n.kind)) {
    if (n.task.empty()) throw EstimatorError("estimator '" + name + "' needs its file: " + n.kind + ":MODULE.pt");
    return n;
  }
  if (!is_learned_kind(n.kind)) throw EstimatorError("estimator '" + n.kind + "' has no weight variants (got '" + name + "')");
  const auto& variants = weight_variants();
  if (std::find(variants.begin(), variants.end(), n.task) == variants.end())
    throw EstimatorError("unknown task '" + n.task + "' in estimator '" + name + "' (" + join(weight_tasks()) +
                         "; ablations: " + join(ablation_variants()) +
                         "; learned policies: " + join(policy_variants()) + ")");
  return n;
}

int index_of_estimator(const std::vector<std::string>& loaded, const std::string& name) {
  auto find = [&](const std::string& n) {
    auto it = std::find(loaded.begin(), loaded.end(), n);
    return it == loaded.end() ? -1 : static_cast<int>(it - loaded.begin());
  };
  if (int i = find(name); i >= 0) return i;
  if (is_learned_kind(name)) return find(name + ":all");
  const std::string all = ":all";
  if (name.size() > all.size() && name.compare(name.size() - all.size(), all.size(), all) == 0) {
    const std::string kind = name.substr(0, name.size() - all.size());
    if (is_learned_kind(kind)) return find(kind);
  }
  return -1;
}

fs::path weight_file(const fs::path& root, const std::string& kind, const std::string& task) {
  return root / "assets" / "weights" / (kind + "-" + task + ".safetensors");
}

std::string resolve_estimator_name(const std::string& name, const fs::path& root) {
  const EstimatorName n = parse_estimator_name(name);
  if (!n.bare) return name;
  std::error_code ec;
  if (fs::is_regular_file(weight_file(root, n.kind, "all"), ec)) return n.kind + ":all";
  for (const auto& task : weight_tasks())
    if (task != "all" && fs::is_regular_file(weight_file(root, n.kind, task), ec)) return n.kind + ":" + task;
  return name;
}

std::vector<std::string> available_estimators(const fs::path& root) {
  std::vector<std::string> names;
  for (const auto& kind : listed_kind_names()) {
    if (!is_learned_kind(kind)) {
      names.push_back(kind);
      continue;
    }
    for (const auto& task : weight_variants()) {
      std::error_code ec;
      if (fs::is_regular_file(weight_file(root, kind, task), ec)) names.push_back(kind + ":" + task);
    }
  }
  for (const auto& kind : estimator_kind_table())
    if (kind.shipped)
      for (const auto& file : kind.shipped(root)) names.push_back(kind.name + ":" + file);
  return names;
}

namespace {

// A file kind's file: the path as given when it exists, else the name in assets/weights/.
fs::path module_file(const fs::path& root, const std::string& given) {
  std::error_code ec;
  if (fs::is_regular_file(given, ec)) return given;
  return root / "assets" / "weights" / given;
}

std::string relative_to_root(const fs::path& file, const fs::path& root) {
  std::error_code ec;
  fs::path rel = fs::relative(file, root, ec);
  return ec || rel.empty() || rel.native().rfind("..", 0) == 0 ? file.string() : rel.string();
}

// The policy config the weights' data came from, against the current one (a note when they differ).
void check_policy_hash(const fs::path& file, const fs::path& root, const std::string& name, std::vector<std::string>& notes) {
  TensorFile tensors = read_safetensors(file);
  auto it = tensors.metadata.find("policy_config_hash");
  if (it == tensors.metadata.end()) {
    notes.push_back(name + ": " + relative_to_root(file, root) + " records no policy config hash");
    return;
  }
  std::string now;
  try {
    now = policy_config_hash(root);
  } catch (const std::exception& e) {
    notes.push_back(name + ": cannot check the policy config the weights were trained with: " + e.what());
    return;
  }
  if (it->second != now)
    notes.push_back(name + ": " + relative_to_root(file, root) + " was trained on data from policy config " +
                    it->second + ", the policy is now " + now + " (collect and train again)");
}

}  // namespace

MadeEstimator make_estimator(const std::string& requested, const fs::path& root) {
  const EstimatorName n = parse_estimator_name(requested);
  if (is_builtin_estimator(n.kind))
    throw EstimatorError("estimator '" + n.kind + "' is built by the episode (use add_estimators)");
  const EstimatorKind& kind = *find_estimator_kind(n.kind);
  MadeEstimator made;
  if (kind.made == EstimatorKind::Made::FromFile) {
    made.name = requested;
    made.file = module_file(root, n.task);
    std::error_code ec;
    if (!fs::is_regular_file(made.file, ec))
      throw EstimatorError("estimator '" + requested + "': " + n.task + " not found (nor " +
                           relative_to_root(root / "assets" / "weights" / n.task, root) + ")");
    try {
      made.estimator = kind.make({root, made.file, made.name});
    } catch (const std::exception& e) {
      throw EstimatorError("estimator '" + requested + "': " + e.what());
    }
    return made;
  }
  if (!kind.learned()) {  // a bad config is a ConfigError naming its file and key
    made.estimator = kind.make({root, {}, n.kind});
    made.name = n.kind;
    return made;
  }
  EstimatorName use = parse_estimator_name(resolve_estimator_name(requested, root));
  use.bare = false;
  const fs::path file = weight_file(root, use.kind, use.task);
  if (n.bare && use.task != "all")  // a bare name: the best variant there is
    made.notes.push_back(n.kind + ": " + relative_to_root(weight_file(root, n.kind, "all"), root) + " not found; using " +
                         use.text() + " (" + relative_to_root(file, root) + ")");
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw EstimatorError("estimator '" + requested + "': weight file " + relative_to_root(file, root) +
                         " not found (available: " + join(available_estimators(root)) + "; make it with "
                         "'set-inspector train --model " + n.kind + " --data DIR --out " + relative_to_root(file, root) + "')");
  made.name = use.text();
  made.file = file;
  try {
    made.estimator = kind.make({root, file, made.name});
    check_policy_hash(file, root, made.name, made.notes);
  } catch (const std::exception& e) {
    throw EstimatorError("estimator '" + requested + "': " + e.what());
  }
  return made;
}

void add_estimators(Episode& episode, const std::vector<std::string>& names, const fs::path& root,
                    std::vector<std::string>* notes) {
  std::vector<MadeEstimator> made(names.size());
  for (size_t i = 0; i < names.size(); ++i) {  // make every one first: a bad name adds nothing
    const EstimatorName n = parse_estimator_name(names[i]);
    if (!is_builtin_estimator(n.kind)) made[i] = make_estimator(names[i], root);
  }
  for (size_t i = 0; i < names.size(); ++i) {
    if (!made[i].estimator) {
      episode.add_builtin_estimator(names[i]);
      continue;
    }
    if (notes) notes->insert(notes->end(), made[i].notes.begin(), made[i].notes.end());
    episode.add_estimator(std::move(made[i].estimator));
  }
}

}  // namespace set
