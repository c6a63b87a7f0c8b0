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

namespace {

// What else shapes a scenario run's numbers: the configs and the estimators' weights.
nlohmann::json inputs_of(const std::vector<std::string>& estimators, const fs::path& root) {
  nlohmann::json inputs = provenance_of(estimators, root);
  inputs["configs"] = configs_hash(root);
  return inputs;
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

void write_scenario_part(const fs::path& out, const ScenarioRunSpec& spec, const std::string& scenario,
                         const fs::path& root, const std::vector<TrialLog>& logs) {
  const std::string text = spec.scenario.dump();
  nlohmann::json manifest = {{"command", "eval --scenario"},
                             {"scenario", scenario},
                             {"scenario_hash", fnv1a_hex(fnv1a(text.data(), text.size()))},
                             {"task", spec.task},
                             {"policy", spec.policy_name},
                             {"seed", spec.seed},
                             {"trials", spec.trials},
                             {"estimators", spec.estimators},
                             {"teacher_forced", spec.teacher_forced}};
  manifest.update(inputs_of(spec.estimators, root));
  write_part_manifest(out, manifest, spec.shard, root);
  write_trials_jsonl(trials_log_beside(out), logs);
}

void merge_scenario_parts(const Parts& parts, const fs::path& out, const fs::path& root) {
  check_results_output(out);
  const nlohmann::json& common = parts.manifest;
  std::vector<std::string> estimators;
  std::string task, scenario;
  uint64_t seed = 0;
  int trials = 0;
  try {
    estimators = common.at("estimators").get<std::vector<std::string>>();
    task = common.at("task");
    scenario = common.at("scenario");
    seed = common.at("seed").get<uint64_t>();
    trials = common.at("trials").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw PartError(parts.paths[0].string() + ": its manifest is not eval --scenario's: " + e.what());
  }
  if (trials < 1 || trials > 100000 || estimators.empty())
    throw PartError(parts.paths[0].string() + ": its manifest's trials or estimators are out of range");
  check_parts_made_here(parts, inputs_of(estimators, root), root);
  std::vector<TrialLog> logs;
  for (size_t p = 0; p < parts.paths.size(); ++p) {
    const fs::path& part = parts.paths[p];
    for (auto& log : read_trials_jsonl(trials_log_beside(part))) {
      if (std::find(estimators.begin(), estimators.end(), log.driver) == estimators.end() || log.task != task ||
          !Shard{static_cast<int>(p), static_cast<int>(parts.paths.size())}.has(log.index))
        throw PartError(trials_log_beside(part).string() + ": trial " + std::to_string(log.index) + " (" + log.task +
                        ", driver " + log.driver + ") is not one of this shard's");
      logs.push_back(std::move(log));
    }
  }
  std::vector<RunResult> runs;
  try {
    runs = scenario_runs(logs, estimators, task, seed, trials);
  } catch (const std::invalid_argument& e) {
    throw PartError(std::string("the parts' trial logs do not make the run: ") + e.what());
  }
  // The unsharded order: each driver's trials in index order, the drivers in --estimators order.
  std::map<std::string, size_t> order;
  for (size_t d = 0; d < estimators.size(); ++d) order[estimators[d]] = d;
  std::sort(logs.begin(), logs.end(), [&](const TrialLog& a, const TrialLog& b) {
    return std::make_pair(order.at(a.driver), a.index) < std::make_pair(order.at(b.driver), b.index);
  });
  write_results(out, scenario_results(scenario, seed, trials, estimators, runs, root), logs);
}

}  // namespace set
