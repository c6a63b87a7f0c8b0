#pragma once
// Where a dataset or a weight file came from: content hashes of files and of the policy's
// configs, and the git revision of the source tree. Recorded in meta.json and in weight metadata
// so that a retuned policy shows which data and weights must be redone (docs/formats.md, "Datasets").
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace set {

// 64-bit FNV-1a, as 16 lowercase hex digits.
std::string fnv1a_hex(uint64_t hash);
uint64_t fnv1a(const void* data, size_t size, uint64_t hash = 0xCBF29CE484222325ull);
// Hash of a file's bytes; throws std::runtime_error naming the file when it cannot be read.
uint64_t hash_file(const std::filesystem::path& file, uint64_t hash = 0xCBF29CE484222325ull);

// The files that define the walking policy: configs/policy/*.json sorted by name, then
// configs/robot.json, relative to root. (Skill configs, configs/skills/*.json, are hashed one by
// one in config_file_hashes: retuning the recovery skill does not change walking data.)
std::vector<std::filesystem::path> policy_config_files(const std::filesystem::path& root);
// A config file's content as hashed: its JSON without the "_comment" keys (at any depth), written
// compactly with sorted keys, so that rewording a comment changes no hash. Throws
// std::runtime_error naming the file when it cannot be read or is not JSON.
std::string config_content(const std::filesystem::path& file);
// FNV-1a over each file's relative name and its config_content, in that order ("fnv1a64:<hex>").
std::string policy_config_hash(const std::filesystem::path& root);
// Every config that shapes the data, each file's own hash of its config_content:
// configs/policy/*.json, configs/skills/*.json, robot, sim, sensors, randomization. Missing files
// are left out.
nlohmann::json config_file_hashes(const std::filesystem::path& root);

// Hash of a dataset directory: its .npy files in name order, names and bytes ("fnv1a64:<hex>").
std::string dataset_hash(const std::filesystem::path& dir);

struct GitRevision {
  std::string commit;  // "unknown" when git or the repository is unavailable
  bool dirty = false;  // uncommitted changes in the tree
};
GitRevision git_revision(const std::filesystem::path& root);

}  // namespace set
