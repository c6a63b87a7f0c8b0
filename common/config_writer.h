#pragma once
// Writes a config file that ConfigReader reads back (what the tuners save): the JSON with its keys
// in the order given, two-space indented, a newline at the end.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace set {

// Throws ConfigError "<file>: cannot write" when the file cannot be opened for writing.
void write_config_file(const std::filesystem::path& file, const nlohmann::ordered_json& j);

// The counterpart of ReadFields (common/config_reader.h): sets json[key] = field for each field of
// a config's fields list, in its order (the ranges are for reading).
template <typename Json>
struct WriteFields {
  Json& json;
  template <typename T, typename... Range>
  void operator()(const std::string& key, const T& field, const Range&...) const {
    json[key] = field;
  }
};

}  // namespace set
