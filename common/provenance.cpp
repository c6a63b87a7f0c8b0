#include "common/provenance.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace set {

namespace fs = std::filesystem;

std::string fnv1a_hex(uint64_t hash) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

uint64_t fnv1a(const void* data, size_t size, uint64_t hash) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 0x100000001B3ull;
  return hash;
}

uint64_t hash_file(const fs::path& file, uint64_t hash) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read the file to hash it");
  std::array<char, 1 << 16> buffer;
  while (in) {
    in.read(buffer.data(), buffer.size());
    hash = fnv1a(buffer.data(), static_cast<size_t>(in.gcount()), hash);
  }
  if (in.bad()) throw std::runtime_error(file.string() + ": read error while hashing");
  return hash;
}

namespace {

std::vector<fs::path> json_files_in(const fs::path& root, const fs::path& folder) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(root / folder, ec)) return files;
  for (const auto& entry : fs::directory_iterator(root / folder))
    if (entry.is_regular_file() && entry.path().extension() == ".json") files.push_back(folder / entry.path().filename());
  std::sort(files.begin(), files.end());
  return files;
}

// FNV-1a over each file's relative name and then what hash_one adds for the file, in order.
uint64_t hash_named_files(const fs::path& base, const std::vector<fs::path>& files,
                          uint64_t (*hash_one)(const fs::path&, uint64_t) = hash_file) {
  uint64_t hash = 0xCBF29CE484222325ull;
  for (const auto& f : files) {
    const std::string name = f.generic_string();
    hash = fnv1a(name.data(), name.size() + 1, hash);  // with the terminating zero: names and bytes cannot run together
    hash = hash_one(base / f, hash);
  }
  return hash;
}

// Drops every "_comment" key, at any depth.
void drop_comments(nlohmann::json& json) {
  if (json.is_object()) {
    json.erase("_comment");
    for (auto& [key, value] : json.items()) drop_comments(value);
  } else if (json.is_array()) {
    for (auto& value : json) drop_comments(value);
  }
}

// A config file's content without comments (config_content) hashed on top of hash: rewording a
// comment changes no hash.
uint64_t hash_config(const fs::path& file, uint64_t hash) {
  const std::string text = config_content(file);
  return fnv1a(text.data(), text.size(), hash);
}

}  // namespace

std::string config_content(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read the file to hash it");
  nlohmann::json json = nlohmann::json::parse(in, nullptr, false);
  if (json.is_discarded()) throw std::runtime_error(file.string() + ": not JSON, cannot hash its content");
  drop_comments(json);
  return json.dump();
}

std::vector<fs::path> policy_config_files(const fs::path& root) {
  std::vector<fs::path> files = json_files_in(root, "configs/policy");
  files.push_back("configs/robot.json");
  return files;
}

nlohmann::json config_file_hashes(const fs::path& root) {
  std::vector<fs::path> files = json_files_in(root, "configs/policy");
  for (auto& f : json_files_in(root, "configs/skills")) files.push_back(f);
  for (const char* f : {"configs/robot.json", "configs/sim.json", "configs/sensors.json", "configs/randomization.json"})
    files.emplace_back(f);
  nlohmann::json hashes = nlohmann::json::object();
  std::error_code ec;
  for (const auto& f : files)
    if (fs::is_regular_file(root / f, ec))
      hashes[f.generic_string()] = "fnv1a64:" + fnv1a_hex(hash_config(root / f, 0xCBF29CE484222325ull));
  return hashes;
}

std::string policy_config_hash(const fs::path& root) {
  return "fnv1a64:" + fnv1a_hex(hash_named_files(root, policy_config_files(root), hash_config));
}

std::string dataset_hash(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().extension() == ".npy") files.push_back(entry.path().filename());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error(dir.string() + ": no .npy files to hash");
  return "fnv1a64:" + fnv1a_hex(hash_named_files(dir, files));
}

namespace {

// First line of a command's standard output; empty when it fails.
std::string first_line_of(const std::string& command) {
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return "";
  std::string out;
  std::array<char, 256> buffer;
  while (std::fgets(buffer.data(), buffer.size(), pipe)) out += buffer.data();
  const int status = ::pclose(pipe);
  if (status != 0) return "";
  auto newline = out.find('\n');
  return newline == std::string::npos ? out : out.substr(0, newline);
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

GitRevision git_revision(const fs::path& root) {
  GitRevision rev;
  const std::string git = "git -C " + shell_quote(root.string()) + " ";
  rev.commit = first_line_of(git + "rev-parse HEAD 2>/dev/null");
  if (rev.commit.empty()) {
    rev.commit = "unknown";
    return rev;
  }
  // Any output from status means changes that the commit does not describe.
  rev.dirty = !first_line_of(git + "status --porcelain --untracked-files=no 2>/dev/null").empty();
  return rev;
}

}  // namespace set
