#include "web/telemetry_format.h"

#include <cmath>
#include <cstdio>

namespace set::web {

namespace {

// Rounded so the stream stays small: 0.1 mm, 0.1 mm/s are far below any estimator's error.
double r4(double x) { return std::isfinite(x) ? std::round(x * 1e4) / 1e4 : 0.0; }

nlohmann::json priv(const Privileged& p) { return {r4(p.h), r4(p.vx), r4(p.vy), r4(p.vz)}; }

}  // namespace

nlohmann::json sample_json(const session::TelemetrySample& s, const std::vector<std::string>& estimators) {
  nlohmann::json est = nlohmann::json::object(), lat = nlohmann::json::object();
  for (size_t i = 0; i < estimators.size() && i < s.estimates.size(); ++i) {
    est[estimators[i]] = priv(s.estimates[i]);
    lat[estimators[i]] = std::round(s.latency_us[i] * 10) / 10;
  }
  return {{"seq", s.seq},
          {"episode", s.episode},
          {"t", r4(s.time)},
          {"truth", priv(s.truth)},
          {"est", std::move(est)},
          {"lat_us", std::move(lat)},
          {"driver", estimators.at(static_cast<size_t>(s.driver))},
          {"cmd", {r4(s.command.vx), r4(s.command.vy), r4(s.command.yaw_rate), r4(s.command.jump_height)}},
          {"state", state_name(s.state)},
          {"contacts", {s.contacts[0], s.contacts[1], s.contacts[2], s.contacts[3]}},
          {"reset", s.reset_triggered},
          {"resets", s.reset_triggers},
          {"rtf", std::round(s.real_time_factor * 1000) / 1000},
          {"req", s.applied_request}};
}

std::string sse_message(const std::vector<session::TelemetrySample>& rows, const std::vector<std::string>& estimators) {
  nlohmann::json samples = nlohmann::json::array();
  for (const auto& r : rows) samples.push_back(sample_json(r, estimators));
  // dump() escapes control characters, so the message is one line.
  return "data: " + nlohmann::json{{"samples", std::move(samples)}}.dump() + "\n\n";
}

std::string telemetry_csv(const std::vector<session::TelemetrySample>& rows,
                          const std::vector<std::string>& estimators) {
  std::string out =
      "seq,episode,t,state,driver,cmd_vx,cmd_vy,cmd_yaw_rate,cmd_jump_height,h_true,vx_true,vy_true,vz_true";
  for (const auto& n : estimators) out += ",h_" + n + ",vx_" + n + ",vy_" + n + ",vz_" + n + ",latency_us_" + n;
  out += ",contact_FR,contact_FL,contact_RR,contact_RL,reset_triggered,reset_triggers,real_time_factor\n";
  char buf[128];
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "%llu,%llu,%.4f,%s,%s", static_cast<unsigned long long>(r.seq),
                  static_cast<unsigned long long>(r.episode), r.time, state_name(r.state),
                  estimators.at(static_cast<size_t>(r.driver)).c_str());
    out += buf;
    std::snprintf(buf, sizeof buf, ",%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%.5f", r.command.vx, r.command.vy,
                  r.command.yaw_rate, r.command.jump_height, r.truth.h, r.truth.vx, r.truth.vy, r.truth.vz);
    out += buf;
    for (size_t i = 0; i < estimators.size(); ++i) {
      const Privileged& e = r.estimates[i];
      std::snprintf(buf, sizeof buf, ",%.5f,%.5f,%.5f,%.5f,%.1f", e.h, e.vx, e.vy, e.vz, r.latency_us[i]);
      out += buf;
    }
    std::snprintf(buf, sizeof buf, ",%d,%d,%d,%d,%d,%d,%.3f\n", r.contacts[0], r.contacts[1], r.contacts[2],
                  r.contacts[3], r.reset_triggered ? 1 : 0, r.reset_triggers, r.real_time_factor);
    out += buf;
  }
  return out;
}

}  // namespace set::web
