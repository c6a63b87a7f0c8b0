#include "engine/lab/evaluation/result_parts.h"

#include <algorithm>
#include <fstream>
#include <map>

#include "common/output_path.h"
#include "common/provenance.h"
#include "common/text.h"
#include "engine/lab/evaluation/eval_results.h"

namespace set {

namespace fs = std::filesystem;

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

void write_scenario_part(const fs::path& out, const ScenarioRunSpec& spec, const std::string& scenario,
                         const fs::path& root, const std::vector<TrialLog>& logs) {
  const std::string text = spec.scenario.dump();
  const nlohmann::json manifest = {{"command", "eval --scenario"},
                                   {"scenario", scenario},
                                   {"scenario_hash", fnv1a_hex(fnv1a(text.data(), text.size()))},
                                   {"task", spec.task},
                                   {"seed", spec.seed},
                                   {"trials", spec.trials},
                                   {"estimators", spec.estimators},
                                   {"teacher_forced", spec.teacher_forced}};
  write_part_manifest(out, manifest, spec.shard, root);
  write_trials_jsonl(trials_log_beside(out), logs);
}

void merge_scenario_parts(const Parts& parts, const fs::path& out, const fs::path& root) {
  check_results_output(out);
  const nlohmann::json& common = parts.manifest;
  std::vector<TrialLog> logs;
  for (const auto& part : parts.paths) {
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
