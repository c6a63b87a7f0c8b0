#include "web/json_body.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/json_text.h"

namespace set::web {

JsonBody::JsonBody(const std::string& body, std::initializer_list<const char*> allowed) {
  if (body.find_first_not_of(" \t\r\n") == std::string::npos) {
    json_ = nlohmann::json::object();
    return;
  }
  try {
    json_ = parse_json(body);
  } catch (const nlohmann::json::exception& e) {  // syntax, or a number out of double's range
    throw HttpError(400, "", std::string("malformed JSON: ") + e.what());
  }
  if (!json_.is_object()) throw HttpError(400, "", "the body must be a JSON object");
  for (auto it = json_.begin(); it != json_.end(); ++it) {
    bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return it.key() == a; });
    if (!known) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw HttpError(400, it.key(), "unknown field '" + it.key() + "' (known: " + list + ")");
    }
  }
}

const nlohmann::json* JsonBody::find(const char* field, bool required) const {
  auto it = json_.find(field);
  if (it == json_.end() || it->is_null()) {
    if (required) throw HttpError(400, field, std::string(field) + ": missing");
    return nullptr;
  }
  return &*it;
}

double JsonBody::number(const char* field, double lo, double hi, const char* unit,
                        std::optional<double> fallback) const {
  const nlohmann::json* v = find(field, !fallback);
  if (!v) return *fallback;
  if (!v->is_number()) throw HttpError(400, field, std::string(field) + ": must be a number");
  double x = v->get<double>();
  if (!std::isfinite(x) || x < lo || x > hi) {
    std::ostringstream s;
    s << field << ": " << x << " is outside [" << lo << ", " << hi << "]" << (*unit ? " " : "") << unit;
    throw HttpError(400, field, s.str());
  }
  return x;
}

long long JsonBody::integer(const char* field, long long lo, long long hi, std::optional<long long> fallback) const {
  const nlohmann::json* v = find(field, !fallback);
  if (!v) return *fallback;
  if (!v->is_number_integer()) throw HttpError(400, field, std::string(field) + ": must be an integer");
  if (v->is_number_unsigned() && v->get<unsigned long long>() > static_cast<unsigned long long>(hi))
    throw HttpError(400, field, std::string(field) + ": is above " + std::to_string(hi));
  long long x = v->get<long long>();
  if (x < lo || x > hi)
    throw HttpError(400, field,
                    std::string(field) + ": " + std::to_string(x) + " is outside [" + std::to_string(lo) + ", " +
                        std::to_string(hi) + "]");
  return x;
}

std::string JsonBody::string(const char* field, const std::vector<std::string>& choices,
                             std::optional<std::string> fallback) const {
  const nlohmann::json* v = find(field, !fallback);
  if (!v) return *fallback;
  if (!v->is_string()) throw HttpError(400, field, std::string(field) + ": must be a string");
  std::string s = *v;
  if (!choices.empty() && std::find(choices.begin(), choices.end(), s) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    throw HttpError(400, field, std::string(field) + ": '" + s + "' is not one of " + list);
  }
  return s;
}

}  // namespace set::web
