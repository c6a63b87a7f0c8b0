#pragma once
// eval --scenario's results.json and its trial log, and its shards: each shard (eval --scenario ...
// --shard I/N --json PART.json) writes a part (a manifest and its trials' logs beside it), which
// merge joins into what the unsharded command would have written, byte for byte.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "common/shard_parts.h"
#include "engine/lab/evaluation/scenario_run.h"
#include "engine/lab/evaluation/trial_log.h"

namespace set {

// results.json's per-trial logs: results.trials.jsonl beside it.
std::filesystem::path trials_log_beside(std::filesystem::path results);
// Checks, before any trial runs, that results.json and its trial log can be written there.
void check_results_output(const std::filesystem::path& out);
// Writes results (indented JSON) and the logs beside it; throws std::runtime_error naming a file
// that cannot be written.
void write_results(const std::filesystem::path& out, const nlohmann::json& results, const std::vector<TrialLog>& logs);

// Writes a shard of eval --scenario as PART.json (its manifest: the command's arguments, the
// scenario's content hash, the source revision and the shard) and PART.trials.jsonl (its trials).
void write_scenario_part(const std::filesystem::path& out, const ScenarioRunSpec& spec, const std::string& scenario,
                         const std::filesystem::path& root, const std::vector<TrialLog>& logs);

// Writes at out, from the parts' trials (read_parts checked that they make one run), the unsharded
// command's results.json and trial log. Throws PartError when the trial logs do not make the run.
void merge_scenario_parts(const Parts& parts, const std::filesystem::path& out, const std::filesystem::path& root);

}  // namespace set
