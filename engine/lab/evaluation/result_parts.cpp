#include "engine/lab/evaluation/result_parts.h"

#include <algorithm>
#include <fstream>
#include <map>

#include "common/json_text.h"
#include "common/output_path.h"
#include "common/provenance.h"
#include "common/text.h"
#include "engine/lab/evaluation/eval_results.h"

namespace set {

namespace fs = std::filesystem;

namespace {

constexpr const char* kPartFormat = "set-inspector results part 1";

nlohmann::json read_part(const fs::path& part) {
  std::ifstream in(part);
  if (!in) throw PartError(part.string() + ": cannot read the part");
  nlohmann::json j;
  try {
    j = parse_json(in);
  } catch (const nlohmann::json::exception& e) {
    throw PartError(part.string() + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || j.value("format", "") != kPartFormat || !j.contains("manifest") ||
      !j["manifest"].is_object() || !j["manifest"].contains("shard"))
    throw PartError(part.string() + ": not a part (written by eval --scenario ... --shard I/N --json PART.json)");
  return j["manifest"];
}

}  // namespace

fs::path trials_log_beside(fs::path results) { return results.replace_extension(".trials.jsonl"); }

void check_results_output(const fs::path& out) {
  check_output_file(out);
  check_output_file(trials_log_beside(out));
}

void write_results(const fs::path& out, const nlohmann::json& results, const std::vector<TrialLog>& logs) {
  std::ofstream json(out);
  json << results.dump(2) << "\n";
  if (!json) throw std::runtime_error("cannot write " + out.string());
  write_trials_jsonl(trials_log_beside(out), logs);
}

nlohmann::json scenario_part_manifest(const ScenarioRunSpec& spec, const std::string& scenario, const fs::path& root) {
  const std::string text = spec.scenario.dump();
  const GitRevision revision = git_revision(root);
  return {{"command", "eval --scenario"},
          {"scenario", scenario},
          {"scenario_hash", fnv1a_hex(fnv1a(text.data(), text.size()))},
          {"task", spec.task},
          {"seed", spec.seed},
          {"trials", spec.trials},
          {"estimators", spec.estimators},
          {"teacher_forced", spec.teacher_forced},
          {"commit", revision.commit},
          {"dirty", revision.dirty},
          {"shard", {{"index", spec.shard.index}, {"count", spec.shard.count}}}};
}

void write_part(const fs::path& out, const nlohmann::json& manifest, const std::vector<TrialLog>& logs) {
  write_results(out, {{"format", kPartFormat}, {"manifest", manifest}}, logs);
}

void merge_scenario_parts(const std::vector<fs::path>& parts, const fs::path& out, const fs::path& root) {
  if (parts.empty()) throw PartError("no parts to merge");
  check_results_output(out);
  nlohmann::json common;
  std::map<int, fs::path> by_index;
  int count = 0;
  for (const auto& part : parts) {
    nlohmann::json manifest = read_part(part);
    const nlohmann::json shard = manifest["shard"];
    manifest.erase("shard");
    if (common.is_null()) {
      common = manifest;
      count = shard.value("count", 0);
    } else if (manifest != common || shard.value("count", 0) != count) {
      std::string key = "shard count";
      for (auto it = common.begin(); it != common.end(); ++it)
        if (!manifest.contains(it.key()) || manifest[it.key()] != it.value()) key = it.key();
      throw PartError(part.string() + ": from another run than " + parts[0].string() + " (its " + key + " differs)");
    }
    const int index = shard.value("index", -1);
    if (index < 0 || index >= count) throw PartError(part.string() + ": shard index out of range");
    if (by_index.count(index))
      throw PartError(part.string() + ": shard " + std::to_string(index) + "/" + std::to_string(count) +
                      " is there twice (also " + by_index[index].string() + ")");
    by_index[index] = part;
  }
  std::vector<std::string> missing;
  for (int i = 0; i < count; ++i)
    if (!by_index.count(i)) missing.push_back(std::to_string(i) + "/" + std::to_string(count));
  if (!missing.empty()) throw PartError("shards missing: " + join(missing) + " (of " + parts[0].string() + "'s run)");

  std::vector<TrialLog> logs;
  for (const auto& [index, part] : by_index) {
    const auto shard_logs = read_trials_jsonl(trials_log_beside(part));
    logs.insert(logs.end(), shard_logs.begin(), shard_logs.end());
  }
  const auto estimators = common["estimators"].get<std::vector<std::string>>();
  const uint64_t seed = common["seed"];
  const int trials = common["trials"];
  std::vector<RunResult> runs;
  try {
    runs = scenario_runs(logs, estimators, common["task"], seed, trials);
  } catch (const std::invalid_argument& e) {
    throw PartError(std::string("the parts' trial logs do not make the run: ") + e.what());
  }
  // The unsharded order: each driver's trials in index order, the drivers in --estimators order.
  std::map<std::string, size_t> order;
  for (size_t d = 0; d < estimators.size(); ++d) order[estimators[d]] = d;
  std::sort(logs.begin(), logs.end(), [&](const TrialLog& a, const TrialLog& b) {
    return std::make_pair(order.at(a.driver), a.index) < std::make_pair(order.at(b.driver), b.index);
  });
  write_results(out, scenario_results(common["scenario"], seed, trials, estimators, runs, root), logs);
}

}  // namespace set
