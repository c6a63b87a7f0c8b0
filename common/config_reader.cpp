#include "common/config_reader.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "common/json_text.h"
#include "common/text.h"

namespace set {

namespace {
std::string range_text(double lo, double hi) {
  std::ostringstream s;
  s << "[" << lo << ", " << hi << "]";
  return s.str();
}
}  // namespace

ConfigReader ConfigReader::from_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot open the file");
  nlohmann::json json;
  try {
    json = parse_json(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError(file.string() + ": not valid JSON: " + e.what());
  }
  if (!json.is_object()) throw ConfigError(file.string() + ": the top level must be a JSON object");
  return ConfigReader(std::move(json), file.string());
}

ConfigReader::ConfigReader(nlohmann::json json, std::string file, std::string prefix)
    : json_(std::move(json)), file_(std::move(file)), prefix_(std::move(prefix)) {}

void ConfigReader::fail(const std::string& key, const std::string& what) const {
  throw ConfigError(file_ + ": key \"" + prefix_ + key + "\": " + what);
}

bool ConfigReader::has(const std::string& key) const { return json_.contains(key); }

const nlohmann::json& ConfigReader::at(const std::string& key) {
  if (!json_.contains(key)) fail(key, "missing");
  read_.insert(key);
  return json_.at(key);
}

double ConfigReader::number(const std::string& key, double lo, double hi) {
  const auto& v = at(key);
  if (!v.is_number()) fail(key, "expected a number in " + range_text(lo, hi) + ", got " + v.dump());
  double x = v.get<double>();
  if (!(x >= lo && x <= hi)) fail(key, "value " + v.dump() + " is outside " + range_text(lo, hi));
  return x;
}

int ConfigReader::integer(const std::string& key, int lo, int hi) {
  const auto& v = at(key);
  if (!v.is_number_integer()) fail(key, "expected an integer in " + range_text(lo, hi) + ", got " + v.dump());
  auto x = v.get<long long>();
  if (x < lo || x > hi) fail(key, "value " + v.dump() + " is outside " + range_text(lo, hi));
  return static_cast<int>(x);
}

bool ConfigReader::boolean(const std::string& key) {
  const auto& v = at(key);
  if (!v.is_boolean()) fail(key, "expected true or false, got " + v.dump());
  return v.get<bool>();
}

std::string ConfigReader::string(const std::string& key, const std::vector<std::string>& allowed) {
  const auto& v = at(key);
  if (!v.is_string()) fail(key, "expected a string, got " + v.dump());
  auto s = v.get<std::string>();
  if (allowed.empty()) return s;
  for (const auto& a : allowed)
    if (a == s) return s;
  fail(key, "value \"" + s + "\" is not one of: " + join(allowed));
}

std::vector<std::string> ConfigReader::string_list(const std::string& key, const std::vector<std::string>& allowed) {
  const auto& v = at(key);
  if (!v.is_array() || v.empty()) fail(key, "expected a non-empty array of strings, got " + v.dump());
  std::vector<std::string> out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_string()) fail(key, "element " + std::to_string(i) + " is not a string: " + v[i].dump());
    out.push_back(v[i].get<std::string>());
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), out.back()) == allowed.end())
      fail(key, "element " + std::to_string(i) + " \"" + out.back() + "\" is not one of: " + join(allowed));
  }
  return out;
}

std::vector<double> ConfigReader::number_list(const std::string& key, double lo, double hi, size_t count) {
  const auto& v = at(key);
  if (!v.is_array() || (count && v.size() != count))
    fail(key, "expected an array of " + (count ? std::to_string(count) + " " : std::string()) +
                  "numbers in " + range_text(lo, hi) + ", got " + v.dump());
  std::vector<double> out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number()) fail(key, "element " + std::to_string(i) + " is not a number: " + v[i].dump());
    double x = v[i].get<double>();
    if (!(x >= lo && x <= hi))
      fail(key, "element " + std::to_string(i) + " = " + v[i].dump() + " is outside " + range_text(lo, hi));
    out.push_back(x);
  }
  return out;
}

std::vector<std::vector<double>> ConfigReader::number_rows(const std::string& key, double lo, double hi,
                                                          size_t count) {
  const auto& v = at(key);
  const std::string shape = "expected an array of arrays of " + std::to_string(count) + " numbers in " +
                            range_text(lo, hi);
  if (!v.is_array() || v.empty()) fail(key, shape + ", got " + v.dump());
  std::vector<std::vector<double>> out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_array() || v[i].size() != count) fail(key, shape + ", element " + std::to_string(i) + " is " + v[i].dump());
    out.emplace_back();
    for (size_t j = 0; j < count; ++j) {
      const auto& x = v[i][j];
      const std::string where = "element " + std::to_string(i) + "[" + std::to_string(j) + "] = " + x.dump();
      if (!x.is_number()) fail(key, where + " is not a number");
      const double value = x.get<double>();
      if (!(value >= lo && value <= hi)) fail(key, where + " is outside " + range_text(lo, hi));
      out.back().push_back(value);
    }
  }
  return out;
}

std::array<double, 2> ConfigReader::interval(const std::string& key, double lo, double hi) {
  const auto range = numbers<2>(key, lo, hi);
  if (range[0] > range[1]) fail(key, "needs [lo, hi] with lo <= hi");
  return range;
}

ConfigReader ConfigReader::child(const std::string& key) {
  const auto& v = at(key);
  if (!v.is_object()) fail(key, "expected an object, got " + v.dump());
  return ConfigReader(v, file_, prefix_ + key + ".");
}

void ConfigReader::finish() const {
  for (const auto& [key, value] : json_.items()) {
    if (!read_.count(key) && key.rfind("_comment", 0) != 0) fail(key, "unknown key");
  }
}

}  // namespace set
