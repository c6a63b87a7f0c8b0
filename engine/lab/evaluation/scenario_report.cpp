#include "engine/lab/evaluation/scenario_report.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "common/text.h"

namespace set {

namespace {

std::string rmse_cells(const std::array<double, 4>& r) {
  char text[96];
  std::snprintf(text, sizeof text, "%.4f | %.3f | %.3f | %.3f", r[0], r[1], r[2], r[3]);
  return text;
}

std::string driver_row(const RunResult& r) {
  char text[256];
  std::snprintf(text, sizeof text, "| %s | %d | %d | %d / %d | [%.2f, %.2f] | %s | %.3f | %.3f | %.3f |\n",
                r.estimator.c_str(), r.falls, r.failures, r.successes, r.attempts, r.success_ci[0], r.success_ci[1],
                rmse_cells(r.rmse).c_str(), r.tracking_rmse[0], r.tracking_rmse[1], r.tracking_rmse[2]);
  return text;
}

// Why trials failed without a fall, and estimators that went non-finite in shadow: a line each.
std::string trial_notes(const std::vector<TrialLog>& logs) {
  std::ostringstream out;
  for (const auto& log : logs) {
    if (!log.failure.empty())
      out << "\nfailed: driver " << log.driver << ", trial " << log.index << ": " << log.failure;
    for (const auto& e : log.estimators)
      if (e.faulted_at >= 0 && e.name != log.driver)
        out << "\nestimator fault: " << e.name << " gave a non-finite estimate at " << seconds_text(e.faulted_at)
            << " (driver " << log.driver << ", trial " << log.index << "); scored up to then";
  }
  return out.str();
}

}  // namespace

std::string skill_request_summary(const std::string& driver, const std::vector<TrialLog>& logs) {
  std::string line;
  for (const char* outcome : kSkillOutcomes) {
    int n = 0;
    for (const auto& log : logs)
      if (log.driver == driver)
        for (const auto& o : log.skill_outcomes) n += o.outcome == outcome;
    if (n > 0) line += (line.empty() ? "" : ", ") + std::string(outcome) + " " + std::to_string(n);
  }
  int fell = 0, stood = 0;  // trials with a fall, and of those stood up within 8 s
  // Per skill, in the order first requested: those that ran, their successes, apex, flights and
  // landings on the body.
  struct PerSkill {
    std::string name;
    int run = 0, successes = 0, flew = 0, touched = 0;
    double apex_sum = 0, flight_sum = 0;
  };
  std::vector<PerSkill> skills;
  for (const auto& log : logs) {
    if (log.driver != driver) continue;
    if (log.fell) ++fell, stood += log.stood_up;
    for (const auto& o : log.skill_outcomes) {
      if (o.apex_m <= 0) continue;  // never started
      const std::string name = o.skill.empty() ? "skills" : o.skill;
      auto it = std::find_if(skills.begin(), skills.end(), [&](const PerSkill& k) { return k.name == name; });
      if (it == skills.end()) it = skills.insert(skills.end(), PerSkill{name});
      ++it->run, it->apex_sum += o.apex_m;
      it->successes += o.outcome == "success";
      it->touched += o.trunk_contact;
      if (o.flight_s > 0) ++it->flew, it->flight_sum += o.flight_s;
    }
  }
  for (const auto& k : skills) {
    char text[240];
    std::snprintf(text, sizeof text,
                  "; %s: run %d, success %d, mean apex %.3f m, mean flight %.3f s (%d flew), "
                  "body on the floor in %d",
                  k.name.c_str(), k.run, k.successes, k.apex_sum / k.run, k.flew > 0 ? k.flight_sum / k.flew : 0.0,
                  k.flew, k.touched);
    line += text;
  }
  if (fell > 0)
    line += "; trials with a fall " + std::to_string(fell) + ", stood up within 8 s " + std::to_string(stood);
  return line;
}

std::string scenario_report(const std::string& file, const ScenarioRunSpec& spec, const std::vector<RunResult>& runs,
                            const std::vector<TrialLog>& logs) {
  std::ostringstream out;
  out << "eval --scenario " << file << ": policy " << spec.policy_name << ", " << spec.trials
      << " trials per driver, seed " << spec.seed
      << "\n\n| driver | falls | failed | success | Wilson 95 % | in-loop h | vx | vy | vz | tracking vx | vy | yaw |\n"
         "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& r : runs) out << driver_row(r);
  for (const auto& driver : spec.estimators) {
    const std::string line = skill_request_summary(driver, logs);
    if (!line.empty()) out << "\nskill requests, driver " << driver << ": " << line;
  }
  out << trial_notes(logs) << "\n";
  return out.str();
}

}  // namespace set
