#include "engine/lab/evaluation/eval_results.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "common/json_text.h"
#include "common/provenance.h"
#include "engine/lab/evaluation/wilson.h"
#include "engine/robot/estimator_factory.h"
#include "estimator/io/safetensors.h"

namespace set {

namespace {

nlohmann::json targets(const std::array<double, 4>& r) {
  return {{"h", r[0]}, {"vx", r[1]}, {"vy", r[2]}, {"vz", r[3]}};
}

nlohmann::json intervals(const std::array<Interval, 4>& r) {
  const auto pair = [](const Interval& i) { return nlohmann::json::array({i.lo, i.hi}); };
  return {{"h", pair(r[0])}, {"vx", pair(r[1])}, {"vy", pair(r[2])}, {"vz", pair(r[3])}};
}

}  // namespace

BootstrapOptions run_bootstrap(uint64_t seed) {
  BootstrapOptions o;
  o.seed = seed;
  return o;
}

RunResult summarize_run(const std::vector<TrialLog>& logs, const std::string& driver, const std::string& task,
                        uint64_t seed, const std::string& condition) {
  RunResult r;
  r.condition = condition;
  r.estimator = driver;
  r.task = task;
  r.seed = seed;
  r.trials = static_cast<int>(logs.size());
  std::map<std::string, std::vector<SquaredErrors>> window_per_trial;
  std::vector<std::string> order;
  std::array<double, 3> tracking{};
  int requests = 0, skill_successes = 0, clean_trials = 0;
  for (const auto& log : logs) {
    for (const auto& e : log.estimators) {
      if (!r.shadow_per_trial.count(e.name)) order.push_back(e.name);
      r.estimator_faults[e.name] += e.faulted_at >= 0;
      r.shadow_per_trial[e.name].push_back(e.whole);
      window_per_trial[e.name].push_back(e.window);
    }
    for (int k = 0; k < 3; ++k) tracking[k] += log.tracking_sum[k];
    r.tracking_ticks += log.tracking_ticks;
    requests += log.skill_requests;
    skill_successes += log.skill_successes;
    clean_trials += !log.fell && log.failure.empty();
    r.diverged += log.diverged;
    r.failures += !log.failure.empty();
    r.falls += log.fell;
    r.stand_ups += log.stood_up;
    r.missed_resets += log.missed_reset;
    r.false_resets += log.false_resets;
  }
  for (const auto& name : order) {
    SquaredErrors whole, window;
    for (const auto& t : r.shadow_per_trial[name]) whole.add(t);
    for (const auto& t : window_per_trial[name]) window.add(t);
    r.shadow_rmse[name] = whole.rmse();
    r.window_rmse[name] = window.rmse();
    r.shadow_ticks[name] = whole.ticks;
    r.window_ticks[name] = window.ticks;
    r.shadow_rmse_ci[name] = rmse_intervals(r.shadow_per_trial[name], run_bootstrap(seed));
    r.window_rmse_ci[name] = rmse_intervals(window_per_trial[name], run_bootstrap(seed));
  }
  if (r.shadow_rmse.count(driver)) r.rmse = r.shadow_rmse[driver], r.rmse_ci = r.shadow_rmse_ci[driver];
  for (int k = 0; k < 3; ++k) r.tracking_rmse[k] = r.tracking_ticks ? std::sqrt(tracking[k] / r.tracking_ticks) : 0.0;
  r.attempts = requests > 0 ? requests : r.trials;
  r.successes = requests > 0 ? skill_successes : clean_trials;
  r.success_rate = r.attempts ? static_cast<double>(r.successes) / r.attempts : 0.0;
  r.success_ci = wilson_interval(r.successes, r.attempts);
  if (r.falls > 0) r.reset_success_rate = static_cast<double>(r.stand_ups) / r.falls;
  return r;
}

nlohmann::json to_json(const RunResult& r) {
  nlohmann::json shadow = nlohmann::json::object(), window = nlohmann::json::object();
  nlohmann::json shadow_ticks = nlohmann::json::object(), window_ticks = nlohmann::json::object();
  for (const auto& [name, v] : r.shadow_rmse) shadow[name] = targets(v);
  for (const auto& [name, v] : r.window_rmse) window[name] = targets(v);
  for (const auto& [name, v] : r.shadow_ticks) shadow_ticks[name] = v;
  for (const auto& [name, v] : r.window_ticks) window_ticks[name] = v;
  nlohmann::json shadow_ci = nlohmann::json::object(), window_ci = nlohmann::json::object();
  for (const auto& [name, v] : r.shadow_rmse_ci) shadow_ci[name] = intervals(v);
  for (const auto& [name, v] : r.window_rmse_ci) window_ci[name] = intervals(v);
  return {{"estimator", r.estimator},
          {"task", r.task},
          {"condition", r.condition},
          {"trials", r.trials},
          {"seed", r.seed},
          {"rmse", targets(r.rmse)},
          {"rmse_ci", intervals(r.rmse_ci)},
          {"shadow_rmse", shadow},
          {"shadow_rmse_ci", shadow_ci},
          {"window_rmse", window},
          {"window_rmse_ci", window_ci},
          {"shadow_ticks", shadow_ticks},
          {"window_ticks", window_ticks},
          {"tracking_rmse", {{"vx", r.tracking_rmse[0]}, {"vy", r.tracking_rmse[1]}, {"yaw", r.tracking_rmse[2]}}},
          {"tracking_ticks", r.tracking_ticks},
          {"attempts", r.attempts},
          {"successes", r.successes},
          {"success_rate", r.success_rate},
          {"success_ci", r.success_ci},
          {"falls", r.falls},
          {"stand_ups", r.stand_ups},
          {"reset_success_rate", r.reset_success_rate ? nlohmann::json(*r.reset_success_rate) : nlohmann::json()},
          {"missed_resets", r.missed_resets},
          {"false_resets", r.false_resets},
          {"diverged", r.diverged},
          {"failures", r.failures},
          {"estimator_faults", r.estimator_faults}};
}

std::vector<RunResult> scenario_runs(const std::vector<TrialLog>& logs, const std::vector<std::string>& drivers,
                                     const std::string& task, uint64_t seed, int trials) {
  std::vector<RunResult> runs;
  for (const auto& driver : drivers) {
    std::vector<TrialLog> mine;
    for (const auto& log : logs)
      if (log.driver == driver) mine.push_back(log);
    std::sort(mine.begin(), mine.end(), [](const TrialLog& a, const TrialLog& b) { return a.index < b.index; });
    for (int i = 0; i < static_cast<int>(mine.size()); ++i)
      if (mine[i].index != i)
        throw std::invalid_argument("driver " + driver + ": trial " + std::to_string(i) +
                                    (mine[i].index > i ? " is missing" : " is there twice"));
    if (static_cast<int>(mine.size()) != trials)
      throw std::invalid_argument("driver " + driver + ": " + std::to_string(mine.size()) + " trials, expected " +
                                  std::to_string(trials));
    runs.push_back(summarize_run(mine, driver, task, seed));
  }
  return runs;
}

nlohmann::json scenario_results(const std::string& scenario, uint64_t seed, int trials,
                                const std::vector<std::string>& estimators, const std::vector<RunResult>& runs,
                                const std::filesystem::path& root) {
  nlohmann::json runs_json = nlohmann::json::array();
  for (const auto& r : runs) runs_json.push_back(to_json(r));
  nlohmann::json results = {{"format", "set-inspector results 1"},
                            {"scenario", scenario},
                            {"seed", seed},
                            {"trials", trials},
                            {"estimators", estimators},
                            {"runs", runs_json}};
  results.update(provenance_of(estimators, root));
  return results;
}

nlohmann::json provenance_of(const std::vector<std::string>& estimators, const std::filesystem::path& root) {
  nlohmann::json weights = nlohmann::json::object(), datasets = nlohmann::json::object();
  for (const auto& name : estimators) {
    if (!is_learned_kind(parse_estimator_name(name).kind) && !is_file_kind(parse_estimator_name(name).kind))
      continue;  // no weight file
    MadeEstimator made = make_estimator(name, root);
    const std::string file = std::filesystem::relative(made.file, root).string();
    weights[file] = fnv1a_hex(hash_file(made.file));
    try {
      TensorFile tensors = read_safetensors(made.file);
      auto it = tensors.metadata.find("data");
      if (it == tensors.metadata.end()) continue;
      for (const auto& d : parse_json(it->second))
        if (d.contains("dir") && d.contains("hash")) datasets[d["dir"].get<std::string>()] = d["hash"];
    } catch (const std::exception&) {
      // make_estimator read the file: only metadata of another shape lands here, and is left out.
    }
  }
  nlohmann::json out = {{"weights", weights}, {"datasets", datasets}};
  std::error_code ec;
  if (std::filesystem::exists(root / "configs" / "policy", ec)) out["policy_config_hash"] = policy_config_hash(root);
  return out;
}

void write_trials_jsonl(const std::filesystem::path& file, const std::vector<TrialLog>& logs) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  for (const auto& log : logs) out << to_json(log).dump() << "\n";
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

std::vector<TrialLog> read_trials_jsonl(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::vector<TrialLog> logs;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    try {
      logs.push_back(trial_log_from_json(parse_json(line)));
    } catch (const std::exception& e) {
      throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": " + e.what());
    }
  }
  return logs;
}

}  // namespace set
