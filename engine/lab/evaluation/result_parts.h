#pragma once
// Sharded evaluations: each shard (eval --scenario ... --shard I/N --json PART.json) writes a part
// (a manifest and its trials' logs beside it); merge checks that the parts belong together and
// writes what the unsharded command would have written, byte for byte.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "engine/lab/evaluation/scenario_run.h"
#include "engine/lab/evaluation/trial_log.h"

namespace set {

// A part that does not belong with the others, or a part missing: the message names the file.
struct PartError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// results.json's per-trial logs: results.trials.jsonl beside it.
std::filesystem::path trials_log_beside(std::filesystem::path results);
// Checks, before any trial runs, that results.json and its trial log can be written there.
void check_results_output(const std::filesystem::path& out);
// Writes results (indented JSON) and the logs beside it; throws std::runtime_error naming a file
// that cannot be written.
void write_results(const std::filesystem::path& out, const nlohmann::json& results, const std::vector<TrialLog>& logs);

// What a shard of eval --scenario ran: the command's arguments, the scenario's content hash, the
// source revision, and the shard. Two parts belong together when all but the shard agree.
nlohmann::json scenario_part_manifest(const ScenarioRunSpec& spec, const std::string& scenario,
                                      const std::filesystem::path& root);
void write_part(const std::filesystem::path& out, const nlohmann::json& manifest, const std::vector<TrialLog>& logs);

// Reads the parts (each PART.json and PART.trials.jsonl), checks that they come from one command
// (everything but the shard equal), that every shard 0..N-1 is there exactly once, and writes at
// out the unsharded command's results.json and trial log. Throws PartError naming the foreign,
// doubled or missing part.
void merge_scenario_parts(const std::vector<std::filesystem::path>& parts, const std::filesystem::path& out,
                          const std::filesystem::path& root);

}  // namespace set
