#include "engine/lab/evaluation/trial_log.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace set {

void ErrorHistogram::add(double error) {
  int bin = static_cast<int>(std::floor((error + limit) / (2 * limit) * kBins));
  counts[std::clamp(bin, 0, kBins - 1)]++;
}

void SquaredErrors::add(const std::array<double, 4>& estimate, const std::array<double, 4>& truth) {
  for (int k = 0; k < 4; ++k) sum[k] += (estimate[k] - truth[k]) * (estimate[k] - truth[k]);
  ++ticks;
}

void SquaredErrors::add(const SquaredErrors& other) {
  for (int k = 0; k < 4; ++k) sum[k] += other.sum[k];
  ticks += other.ticks;
}

std::array<double, 4> SquaredErrors::rmse() const {
  std::array<double, 4> r{};
  for (int k = 0; k < 4; ++k) r[k] = ticks ? std::sqrt(sum[k] / ticks) : 0.0;
  return r;
}

const EstimatorErrors* TrialLog::find(const std::string& name) const {
  for (const auto& e : estimators)
    if (e.name == name) return &e;
  return nullptr;
}

namespace {

nlohmann::json squared_json(const SquaredErrors& s) { return {{"sum", s.sum}, {"ticks", s.ticks}}; }
SquaredErrors squared_from(const nlohmann::json& j) {
  SquaredErrors s;
  s.sum = j.at("sum").get<std::array<double, 4>>();
  s.ticks = j.at("ticks").get<int64_t>();
  return s;
}

}  // namespace

nlohmann::json to_json(const TrialLog& log) {
  nlohmann::json estimators = nlohmann::json::array();
  for (const auto& e : log.estimators) {
    nlohmann::json histogram = nlohmann::json::array();
    for (const auto& h : e.histogram) histogram.push_back({{"limit", h.limit}, {"counts", h.counts}});
    estimators.push_back({{"name", e.name},
                          {"whole", squared_json(e.whole)},
                          {"window", squared_json(e.window)},
                          {"histogram", histogram},
                          {"faulted_at", e.faulted_at}});
  }
  nlohmann::json outcomes = nlohmann::json::array();
  for (const auto& o : log.skill_outcomes)
    outcomes.push_back({{"t", o.requested_at},
                        {"skill", o.skill},
                        {"outcome", o.outcome},
                        {"rotation_deg", o.rotation_deg},
                        {"heading_deg", o.heading_deg},
                        {"apex_m", o.apex_m},
                        {"trunk_contact", o.trunk_contact},
                        {"flight_s", o.flight_s}});
  return {{"task", log.task},
          {"driver", log.driver},
          {"condition", log.condition},
          {"index", log.index},
          {"seed", log.seed},
          {"domain",
           {{"friction", log.domain.friction},
            {"payload_mass", log.domain.payload_mass},
            {"motor_strength", log.domain.motor_strength},
            {"kp_scale", log.domain.kp_scale}}},
          {"estimators", estimators},
          {"tracking_sum", log.tracking_sum},
          {"tracking_ticks", log.tracking_ticks},
          {"skill_requests", log.skill_requests},
          {"skill_started", log.skill_started},
          {"skill_successes", log.skill_successes},
          {"fell", log.fell},
          {"fell_at", log.fell_at},
          {"reset_triggers", log.reset_triggers},
          {"false_resets", log.false_resets},
          {"missed_reset", log.missed_reset},
          {"stood_up", log.stood_up},
          {"diverged", log.diverged},
          {"skill_outcomes", outcomes},
          {"failure", log.failure}};
}

TrialLog trial_log_from_json(const nlohmann::json& j) {
  try {
    TrialLog log;
    log.task = j.at("task");
    log.driver = j.at("driver");
    log.condition = j.at("condition");
    log.index = j.at("index");
    log.seed = j.at("seed");
    if (j.contains("domain")) {  // optional: records written before it have none
      const auto& d = j.at("domain");
      log.domain = {d.at("friction"), d.at("payload_mass"), d.at("motor_strength"), d.at("kp_scale")};
    }
    for (const auto& e : j.at("estimators")) {
      EstimatorErrors errors;
      errors.name = e.at("name");
      errors.whole = squared_from(e.at("whole"));
      errors.window = squared_from(e.at("window"));
      const auto& histogram = e.at("histogram");
      for (size_t k = 0; k < 4 && k < histogram.size(); ++k) {
        errors.histogram[k].limit = histogram[k].at("limit");
        errors.histogram[k].counts = histogram[k].at("counts").get<std::array<int64_t, ErrorHistogram::kBins>>();
      }
      errors.faulted_at = e.value("faulted_at", -1.0);
      log.estimators.push_back(errors);
    }
    log.tracking_sum = j.at("tracking_sum").get<std::array<double, 3>>();
    log.tracking_ticks = j.at("tracking_ticks");
    log.skill_requests = j.at("skill_requests");
    log.skill_started = j.at("skill_started");
    log.skill_successes = j.at("skill_successes");
    log.fell = j.at("fell");
    log.fell_at = j.at("fell_at");
    log.reset_triggers = j.at("reset_triggers");
    log.false_resets = j.at("false_resets");
    log.missed_reset = j.at("missed_reset");
    log.stood_up = j.at("stood_up");
    log.diverged = j.value("diverged", false);  // optional: a record without them had neither
    log.failure = j.value("failure", "");
    if (j.contains("skill_outcomes"))  // optional: records written before it have none
      for (const auto& o : j.at("skill_outcomes"))
        log.skill_outcomes.push_back({o.at("t"), o.at("outcome"), o.value("skill", ""), o.at("rotation_deg"),
                                      o.at("heading_deg"), o.value("apex_m", 0.0), o.value("trunk_contact", false),
                                      o.value("flight_s", 0.0)});
    return log;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("bad trial record: ") + e.what());
  }
}

}  // namespace set
