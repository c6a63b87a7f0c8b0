#pragma once
// Reads JSON configs with errors that name the file, the key and the allowed range.
// Every key must be read: unknown keys are an error (ConfigReader::finish).
#include <array>
#include <concepts>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace set {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ConfigReader {
 public:
  // Parses the file; a missing file or a JSON syntax error throws ConfigError naming it.
  static ConfigReader from_file(const std::filesystem::path& file);
  ConfigReader(nlohmann::json json, std::string file, std::string prefix = "");

  double number(const std::string& key, double lo, double hi);
  int integer(const std::string& key, int lo, int hi);
  bool boolean(const std::string& key);
  std::string string(const std::string& key, const std::vector<std::string>& allowed = {});
  template <size_t N>
  std::array<double, N> numbers(const std::string& key, double lo, double hi) {
    std::array<double, N> out{};
    auto values = number_list(key, lo, hi, N);
    for (size_t i = 0; i < N; ++i) out[i] = values[i];
    return out;
  }
  // A non-empty array of strings, each one of `allowed` when that is given.
  std::vector<std::string> string_list(const std::string& key, const std::vector<std::string>& allowed = {});
  // count 0 means any length.
  std::vector<double> number_list(const std::string& key, double lo, double hi, size_t count = 0);
  // An array of rows of N numbers each (e.g. commands [vx, vy, yaw rate]), every number in [lo, hi].
  template <size_t N>
  std::vector<std::array<double, N>> number_rows(const std::string& key, double lo, double hi) {
    std::vector<std::array<double, N>> out;
    for (const auto& values : number_rows(key, lo, hi, N)) {
      out.emplace_back();
      for (size_t i = 0; i < N; ++i) out.back()[i] = values[i];
    }
    return out;
  }
  std::vector<std::vector<double>> number_rows(const std::string& key, double lo, double hi, size_t count);
  // [a, b] with lo <= a <= b <= hi: a range to draw from.
  std::array<double, 2> interval(const std::string& key, double lo, double hi);
  // read(key, field, ...): the reader of the field's type, so that a loader says each key once per line.
  void read(const std::string& key, double& out, double lo, double hi) { out = number(key, lo, hi); }
  template <std::integral Int>
  void read(const std::string& key, Int& out, int lo, int hi) {
    out = static_cast<Int>(integer(key, lo, hi));
  }
  template <size_t N>
  void read(const std::string& key, std::array<double, N>& out, double lo, double hi) {
    out = numbers<N>(key, lo, hi);
  }
  void read(const std::string& key, std::vector<double>& out, double lo, double hi) { out = number_list(key, lo, hi); }
  void read(const std::string& key, bool& out) { out = boolean(key); }
  void read(const std::string& key, std::string& out, const std::vector<std::string>& allowed = {}) {
    out = string(key, allowed);
  }
  bool has(const std::string& key) const;
  ConfigReader child(const std::string& key);
  // Reads the object under key with read(ConfigReader&) and refuses its unknown keys.
  template <typename Read>
  auto section(const std::string& key, Read read) {
    ConfigReader c = child(key);
    auto value = read(c);
    c.finish();
    return value;
  }
  // Reads the object under key into out with read(ConfigReader&, T&) and refuses its unknown keys.
  template <typename T, typename Read>
  void read_section(const std::string& key, T& out, Read read) {
    ConfigReader c = child(key);
    read(c, out);
    c.finish();
  }
  // Reads a whole file into a T with read(ConfigReader&, T&) and refuses its unknown keys.
  template <typename T, typename Read>
  static T load_into(const std::filesystem::path& file, Read read) {
    ConfigReader r = from_file(file);
    T value{};
    read(r, value);
    r.finish();
    return value;
  }

  // Throws if any key of this object was never read (typos are errors, not silent defaults).
  void finish() const;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  const std::string& file() const { return file_; }

 private:
  const nlohmann::json& at(const std::string& key);
  nlohmann::json json_;
  std::string file_;
  std::string prefix_;
  std::set<std::string> read_;
};

// One list of a config's keys for loading and saving it: a fields(config, visit) function calls
// visit(key, field, range...) for each key in the file's order; ReadFields reads each field as
// ConfigReader::read does (WriteFields, common/config_writer.h, writes them).
struct ReadFields {
  ConfigReader& reader;
  template <typename T, typename... Range>
  void operator()(const std::string& key, T& field, const Range&... range) const {
    reader.read(key, field, range...);
  }
};

}  // namespace set
