#pragma once
// A config read once per file and kept for the process: for code that needs the same config in
// every trial (the fall rule, the suites' plans), where reading the file each time would be waste.
// A file that fails to load throws each time it is asked for (ConfigError naming file and key).
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace set {

template <typename Config>
const Config& config_once(const std::filesystem::path& file, Config (*load)(const std::filesystem::path&)) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<const Config>> loaded;  // file -> config
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = loaded[file.lexically_normal().string()];
  if (!slot) slot = std::make_unique<const Config>(load(file));
  return *slot;
}

}  // namespace set
