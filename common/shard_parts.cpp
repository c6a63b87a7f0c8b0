#include "common/shard_parts.h"

#include <algorithm>
#include <fstream>
#include <map>

#include "common/json_text.h"
#include "common/provenance.h"
#include "common/text.h"

namespace set {

namespace fs = std::filesystem;

namespace {

constexpr const char* kPartFormat = "set-inspector results part 1";

struct PartFile {
  nlohmann::json manifest, layout;
};

// A layout, if given, is an object whose threads (if any) is an integer and wall_seconds a number.
bool layout_is_valid(const nlohmann::json& layout) {
  return layout.is_object() && (!layout.contains("threads") || layout["threads"].is_number_integer()) &&
         (!layout.contains("wall_seconds") || layout["wall_seconds"].is_number());
}

PartFile read_part(const fs::path& part) {
  const fs::path file = part_manifest_file(part);
  std::ifstream in(file);
  if (!in) throw PartError(part.string() + ": cannot read the part (" + file.string() + ")");
  nlohmann::json j;
  try {
    j = parse_json(in);
  } catch (const nlohmann::json::exception& e) {
    throw PartError(part.string() + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != kPartFormat || !j.contains("manifest") ||
      !j["manifest"].is_object() || !j["manifest"].contains("shard") || !j["manifest"]["shard"].is_object() ||
      !j["manifest"].contains("command") || !j["manifest"]["command"].is_string() ||
      (j.contains("layout") && !layout_is_valid(j["layout"])))
    throw PartError(part.string() + ": not a part (written by a command given --shard I/N)");
  return {j["manifest"], j.contains("layout") ? j["layout"] : nlohmann::json::object()};
}

void add_revision(nlohmann::json& manifest, const fs::path& root) {
  const GitRevision revision = git_revision(root);
  manifest["commit"] = revision.commit;
  manifest["dirty"] = revision.dirty;
}

// The first key of `keys` that `other` lacks or holds another value under, "" if none.
std::string key_differing(const nlohmann::json& keys, const nlohmann::json& other) {
  for (auto it = keys.begin(); it != keys.end(); ++it)
    if (!other.contains(it.key()) || other[it.key()] != it.value()) return it.key();
  return "";
}

// The first key whose value differs between a and b (a key only one has counts), "" if none.
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b) {
  const std::string key = key_differing(a, b);
  return key.empty() ? key_differing(b, a) : key;
}

// A shard's index or count as written (0..100000, like --shard), or -1.
int shard_field(const nlohmann::json& shard, const char* key) {
  const auto it = shard.find(key);
  if (it == shard.end() || !it->is_number_integer()) return -1;
  const int64_t value = it->get<int64_t>();
  return value >= 0 && value <= 100000 ? static_cast<int>(value) : -1;
}

}  // namespace

fs::path part_manifest_file(const fs::path& part) {
  std::error_code ec;
  return fs::is_directory(part, ec) ? part / "part.json" : part;
}

void write_part_manifest(const fs::path& file, nlohmann::json manifest, const Shard& shard, const fs::path& root,
                         const nlohmann::json& layout) {
  add_revision(manifest, root);
  manifest["shard"] = {{"index", shard.index}, {"count", shard.count}};
  std::ofstream out(file);
  out << nlohmann::json{{"format", kPartFormat}, {"manifest", manifest}, {"layout", layout}}.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

Parts read_parts(const std::vector<fs::path>& paths) {
  if (paths.empty()) throw PartError("no parts to merge");
  Parts parts;
  std::map<int, std::pair<fs::path, nlohmann::json>> by_index;
  int count = 0;
  for (const auto& path : paths) {
    PartFile part = read_part(path);
    const nlohmann::json shard = part.manifest["shard"];
    part.manifest.erase("shard");
    if (parts.manifest.is_null()) {
      parts.manifest = part.manifest;
      count = shard_field(shard, "count");
      if (count < 1) throw PartError(path.string() + ": shard count out of range");
    } else if (part.manifest != parts.manifest || shard_field(shard, "count") != count) {
      std::string key = first_difference(parts.manifest, part.manifest);
      if (key.empty()) key = "shard count";
      throw PartError(path.string() + ": from another run than " + paths[0].string() + " (its " + key + " differs)");
    }
    const int index = shard_field(shard, "index");
    if (index < 0 || index >= count) throw PartError(path.string() + ": shard index out of range");
    if (by_index.count(index))
      throw PartError(path.string() + ": shard " + std::to_string(index) + "/" + std::to_string(count) +
                      " is there twice (also " + by_index[index].first.string() + ")");
    by_index[index] = {path, part.layout};
  }
  std::vector<std::string> missing;
  for (int i = 0; i < count; ++i)
    if (!by_index.count(i)) missing.push_back(std::to_string(i) + "/" + std::to_string(count));
  if (missing.size() > 8) {
    const size_t more = missing.size() - 8;
    missing.resize(8);
    missing.push_back("and " + std::to_string(more) + " more");
  }
  if (!missing.empty()) throw PartError("shards missing: " + join(missing) + " (of " + paths[0].string() + "'s run)");
  for (auto& [index, part] : by_index) {
    parts.paths.push_back(part.first);
    parts.layouts.push_back(part.second);
  }
  return parts;
}

nlohmann::json configs_hash(const fs::path& root) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(root / "configs", ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec)) files.push_back(fs::relative(it->path(), root));
  std::sort(files.begin(), files.end());
  uint64_t hash = fnv1a("", 0);
  for (const auto& f : files) {
    const std::string name = f.generic_string();
    hash = fnv1a(name.data(), name.size() + 1, hash);  // the name and its terminating 0
    hash = hash_file(root / f, hash);
  }
  return "fnv1a64:" + fnv1a_hex(hash);
}

void check_parts_made_here(const Parts& parts, nlohmann::json expected, const fs::path& root) {
  add_revision(expected, root);
  const std::string key = key_differing(expected, parts.manifest);
  if (!key.empty())
    throw PartError(parts.paths[0].string() +
                    " and its parts were made from other inputs than this merge has (the manifests differ in '" + key +
                    "': merge where the shards ran, with the same build, configs and weights)");
}

}  // namespace set
