#pragma once
// The parts of a sharded run (eval --scenario, eval --suite paper, collect with --shard I/N): each
// part carries a manifest naming the command, its arguments, the source revision and the shard.
// Parts belong together when their manifests agree on everything but the shard, and a run is whole
// when every shard 0..N-1 is there exactly once. The commands' merges (set-inspector merge) start here.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/shard.h"

namespace set {

// A part that does not belong with the others, or a part missing: the message names the file.
struct PartError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Where a part's manifest is: PART itself for a file part (PART.json), PART/part.json for a folder.
std::filesystem::path part_manifest_file(const std::filesystem::path& part);

// Writes the manifest file of a part: the command's manifest with the shard and the source revision
// (commit, dirty) added, and `layout` beside it (how the shard ran: threads, wall time), which merge
// reports but does not compare.
void write_part_manifest(const std::filesystem::path& file, nlohmann::json manifest, const Shard& shard,
                         const std::filesystem::path& root, const nlohmann::json& layout = nlohmann::json::object());

struct Parts {
  nlohmann::json manifest;                   // what they share (the shard taken out)
  std::vector<std::filesystem::path> paths;  // as given, in shard order 0..N-1
  std::vector<nlohmann::json> layouts;       // in shard order
  std::string command() const { return manifest.value("command", ""); }
};

// Reads every part's manifest and checks that they come from one run and that it is whole. Throws
// PartError naming the unreadable, foreign, doubled or missing part.
Parts read_parts(const std::vector<std::filesystem::path>& parts);

// Checks that the parts were made from the inputs this source tree (root, with its revision) has:
// every key of `expected` (and commit, dirty) must have the same value in the parts' manifest;
// otherwise PartError names the first key that differs.
void check_parts_made_here(const Parts& parts, nlohmann::json expected, const std::filesystem::path& root);

// One hash of every file under root/configs, names and bytes in name order ("fnv1a64:<hex>"): a
// manifest's "configs", so that parts made with other configs are told apart.
nlohmann::json configs_hash(const std::filesystem::path& root);

}  // namespace set
