#pragma once
// The JSON body of a POST, checked field by field: malformed JSON, a body that is not an object,
// unknown fields, wrong types and out-of-range values all throw HttpError 400 naming the field.
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "web/http_error.h"

namespace set::web {

class JsonBody {
 public:
  // An empty body is {}. allowed: every field the route knows.
  JsonBody(const std::string& body, std::initializer_list<const char*> allowed);

  bool has(const char* field) const { return json_.contains(field); }
  // A number in [lo, hi] (unit for the message); fallback when absent, or 400 "missing" without one.
  double number(const char* field, double lo, double hi, const char* unit, std::optional<double> fallback = {}) const;
  // An integer in [lo, hi].
  long long integer(const char* field, long long lo, long long hi, std::optional<long long> fallback = {}) const;
  // A string; if choices is non-empty it must be one of them.
  std::string string(const char* field, const std::vector<std::string>& choices = {},
                     std::optional<std::string> fallback = {}) const;
  const nlohmann::json& json() const { return json_; }

 private:
  const nlohmann::json* find(const char* field, bool required) const;
  nlohmann::json json_;
};

}  // namespace set::web
