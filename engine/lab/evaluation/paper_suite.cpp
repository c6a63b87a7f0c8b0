#include "engine/lab/evaluation/paper_suite.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>

#include "common/config_reader.h"
#include "common/output_path.h"
#include "common/provenance.h"
#include "engine/lab/evaluation/paper_plan.h"
#include "engine/lab/evaluation/paper_report.h"
#include "engine/lab/evaluation/plots.h"
#include "engine/lab/evaluation/trials.h"
#include "engine/lab/figures/training_curves.h"
#include "engine/lab/training/walk_train_run.h"
#include "engine/policy/learned_walk.h"
#include "engine/robot/estimator_factory.h"

namespace set {

namespace fs = std::filesystem;

PaperConfig load_paper_config(const fs::path& file) {
  ConfigReader r = ConfigReader::from_file(file);
  PaperConfig c;
  r.read("trials", c.trials, 1, 100000);
  ConfigReader s = r.child("stress");
  s.read("noise_scale", c.noise_scale, 0, 10);
  c.friction = s.interval("friction", 0.05, 3);
  c.payload_mass = s.interval("payload_mass", 0, 5);
  c.motor_strength = s.interval("motor_strength", 0.3, 1.5);
  c.pd_gain_scale = s.interval("pd_gain_scale", 0.3, 2);
  s.finish();
  r.finish();
  return c;
}

PaperConfig paper_config(const fs::path& root) {
  return load_paper_config(root / "configs" / "evaluation" / "paper.json");
}

EngineConfig stressed(EngineConfig engine, const PaperConfig& paper) {
  auto& n = engine.sensors;
  for (double* scale : {&n.omega, &n.gravity, &n.q, &n.qd, &n.accel, &n.gyro_bias_walk, &n.accel_bias_walk})
    *scale *= paper.noise_scale;
  auto& r = engine.randomization;
  r.friction = paper.friction;
  r.payload_mass = paper.payload_mass;
  r.motor_strength = paper.motor_strength;
  r.pd_gain_scale = paper.pd_gain_scale;
  return engine;
}

namespace {

// One trial of one available run.
struct Job {
  int run, trial;
};

// The suite as planned: its config, its plan, and every available run's trial scenarios.
struct Suite {
  PaperConfig paper;
  std::vector<std::string> tables;      // selected (empty: all)
  std::vector<std::string> estimators;  // beside the registry's (--estimators; empty: none)
  bool has_table(const std::string& t) const { return table_selected(tables, t); }
  PaperPlan plan;
  std::vector<int> run_of_plan;                  // the plan entry of each available run
  std::vector<std::vector<Scenario>> scenarios;  // each available run's trials
  const ScenarioRunSpec& spec(size_t run) const { return plan.runs[run_of_plan[run]].spec; }
  // "jump / truth / nominal": a run's name in the manifest and in messages.
  std::string key(size_t run) const { return run_key(spec(run).task, spec(run).driver, spec(run).condition); }
  static std::string run_key(const std::string& task, const std::string& driver, const std::string& condition) {
    return task + " / " + driver + " / " + condition;
  }
  // Every trial of every run in plan order is one job, numbered from 0; a shard takes job j when
  // j mod N = I. Sharded or not, each keeps its trial's scenario and seed.
  std::vector<Job> jobs(const Shard& shard) const {
    std::vector<Job> out;
    int index = 0;
    for (size_t r = 0; r < scenarios.size(); ++r)
      for (int i = 0; i < static_cast<int>(scenarios[r].size()); ++i, ++index)
        if (shard.has(index)) out.push_back({static_cast<int>(r), i});
    return out;
  }
};

void create_output_folder(const fs::path& out) {
  std::error_code ec;
  fs::create_directory(out, ec);
  if (ec) throw std::runtime_error(out.string() + ": cannot create the output directory: " + ec.message());
}

Suite plan_suite(const fs::path& root, int trials, uint64_t seed, const std::vector<std::string>& tables,
                 const std::vector<std::string>& estimators, PaperSuiteResult& result) {
  Suite suite;
  suite.paper = paper_config(root);
  suite.tables = tables;
  suite.estimators = estimators;
  result.trials = trials > 0 ? trials : suite.paper.trials;
  suite.plan = plan_paper_suite(root, suite.paper, result.trials, seed, tables, estimators);
  result.plan = suite.plan.runs;
  result.notes = suite.plan.notes;
  result.resolved = suite.plan.resolved;
  result.provenance = provenance_of(suite.plan.all_estimators, root);
  for (size_t p = 0; p < suite.plan.runs.size(); ++p) {
    if (!suite.plan.runs[p].unavailable.empty()) continue;
    suite.run_of_plan.push_back(static_cast<int>(p));
    suite.scenarios.push_back(trial_scenarios(suite.plan.runs[p].spec));
  }
  return suite;
}

// What a part of this suite ran: the arguments, the configs, the weights and the plan.
nlohmann::json suite_manifest(const Suite& suite, const PaperSuiteResult& result, uint64_t seed, const fs::path& root) {
  nlohmann::json plan = nlohmann::json::array();
  for (const auto& p : suite.plan.runs)
    plan.push_back(Suite::run_key(p.spec.task, p.spec.driver, p.spec.condition) +
                   (p.unavailable.empty() ? "" : " (not run: " + p.unavailable + ")"));
  nlohmann::json manifest = {{"command", "eval --suite paper"}, {"seed", seed},           {"trials", result.trials},
                             {"configs", configs_hash(root)},   {"tables", suite.tables}, {"plan", plan}};
  if (!suite.estimators.empty()) manifest["estimators"] = suite.estimators;
  manifest.update(result.provenance);
  return manifest;
}

// Fig. 3's analogue: the training curve of each learned policy whose run folder ships
// (learned_policy_run), named by its first Table I row (rl-walk's is Ground-true), when the
// I-learned table is in the suite. A missing or unreadable curve is a note.
std::vector<TrainingCurve> learned_training_curves(const Suite& suite, const fs::path& root,
                                                   std::vector<std::string>& notes) {
  if (!suite.has_table("I-learned")) return {};
  std::vector<TrainingCurve> curves;
  std::vector<std::string> seen;
  for (const auto& row : learned_rows()) {
    if (std::find(seen.begin(), seen.end(), row.policy) != seen.end()) continue;
    seen.push_back(row.policy);
    const fs::path file = learned_policy_run(root, row.policy) / "curve.csv";
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      notes.push_back("Fig. 3: no training curve for " + row.policy + " (" + file.string() + ")");
      continue;
    }
    try {
      curves.push_back(read_walk_curve(file, row.label));
    } catch (const RlRunError& e) {
      notes.push_back(std::string("Fig. 3: ") + e.what());
    }
  }
  return curves;
}

// Writes DIR's trial log, traces, figures, results.json and report.md; logs[r] holds every trial of
// available run r, in index order.
void write_suite(const Suite& suite, PaperSuiteResult& result, const std::vector<std::vector<TrialLog>>& logs,
                 uint64_t seed, const fs::path& out, const fs::path& root, int threads) {
  const PaperPlan& plan = suite.plan;
  const PaperConfig& paper = suite.paper;
  for (size_t r = 0; r < logs.size(); ++r) {
    const auto& spec = suite.spec(r);
    result.runs.push_back(summarize_run(logs[r], spec.driver, spec.task, spec.seed, spec.condition));
    result.logs.insert(result.logs.end(), logs[r].begin(), logs[r].end());
  }
  create_output_folder(out);
  write_trials_jsonl(out / "trials.jsonl", result.logs);

  // Traces: trial 0 of each truth-driven nominal run, replayed with the trace on, each on a thread
  // of its own (the figures' order is the runs').
  std::vector<size_t> traced;
  for (size_t r = 0; r < logs.size(); ++r)
    if (suite.spec(r).driver == "truth" && suite.spec(r).condition == "nominal") traced.push_back(r);
  parallel_for(static_cast<int>(traced.size()), threads, [&](int t) {
    const size_t r = traced[t];
    const auto& spec = suite.spec(r);
    Trace trace;
    run_scenario_trial(spec, suite.scenarios[r][0], 0, &trace);
    write_trace_csv(out / ("trace-" + spec.task + ".csv"), trace);
    // The headline estimators and the task's own: a dozen variants in one panel hide each other.
    std::vector<std::string> shown = {"kf", "set:" + spec.task, "mlp:" + spec.task};
    if (spec.policy_name != "model")  // a learned policy's own estimators
      for (const std::string kind : {"set:", "mlp:"}) shown.push_back(kind + spec.policy_name);
    for (const std::string kind : {"set", "mlp"})
      if (plan.resolved.count(kind)) shown.push_back(plan.resolved.at(kind));
    plot_trace(out / ("trace-" + spec.task + ".png"), trace,
               spec.task + ": estimated vs true o' (trial 0, truth driving)", shown);
    plot_error_histograms(out / ("errors-" + spec.task + ".png"), logs[r],
                          spec.task + ": per-tick error histograms (truth driving, shadow, all trials)");
  });
  std::vector<std::string> figures;
  for (size_t r : traced)
    for (const std::string kind : {"trace-", "errors-"}) figures.push_back(kind + suite.spec(r).task + ".png");
  const CrossTransfer cross = cross_transfer(result.runs, plan);
  if (suite.has_table("II")) {
    plot_cross_transfer(out / "fig4-cross-transfer.png", cross);
    figures.push_back("fig4-cross-transfer.png");
  }
  if (const auto curves = learned_training_curves(suite, root, result.notes); !curves.empty()) {
    plot_training_curves(out / "fig3-training-curves.png", curves,
                         "Fig. 3 analogue: PPO training of the walking policies (shipped runs)");
    figures.push_back("fig3-training-curves.png");
  }

  nlohmann::json runs = nlohmann::json::array();
  for (const auto& run : result.runs) runs.push_back(to_json(run));
  nlohmann::json unavailable = nlohmann::json::array();
  for (const auto& p : plan.runs)
    if (!p.unavailable.empty())
      unavailable.push_back(
          {{"task", p.spec.task}, {"driver", p.spec.driver}, {"condition", p.spec.condition}, {"why", p.unavailable}});
  nlohmann::json results = {{"format", "set-inspector results 1"},
                            {"suite", "paper"},
                            {"seed", seed},
                            {"trials", result.trials},
                            {"stress",
                             {{"noise_scale", paper.noise_scale},
                              {"friction", paper.friction},
                              {"payload_mass", paper.payload_mass},
                              {"motor_strength", paper.motor_strength},
                              {"pd_gain_scale", paper.pd_gain_scale}}},
                            {"estimators", result.resolved},
                            {"notes", result.notes},
                            {"unavailable", unavailable},
                            {"runs", runs}};
  // How it ran: threads and wall time in one go, or each shard's.
  if (result.shards.empty()) {
    results["threads"] = result.threads;
    results["wall_seconds"] = result.seconds;
  } else {
    results["shards"] = result.shards;
  }
  results.update(result.provenance);
  std::ofstream(out / "results.json") << results.dump(2) << "\n";
  std::ofstream report(out / "report.md");
  report << paper_report(result, paper, trial_rules(root), plan, cross, figures);
  if (!report) throw std::runtime_error("cannot write " + (out / "report.md").string());
}

}  // namespace

PaperSuiteResult run_paper_suite(const PaperSuiteOptions& options) {
  check_output_folder(options.out);  // before hours of trials, not after
  std::error_code ec;
  if (!options.shard.whole() && fs::exists(options.out, ec))
    throw OutputPathError(options.out.string() + ": exists already (a part is never written over)");
  PaperSuiteResult result;
  result.threads = options.threads;
  const Suite suite = plan_suite(options.root, options.trials, options.seed, options.tables, options.estimators, result);

  // Every trial is one job, so both cores stay busy to the end.
  const std::vector<Job> jobs = suite.jobs(options.shard);
  std::vector<std::vector<TrialLog>> logs(suite.scenarios.size());
  for (size_t r = 0; r < suite.scenarios.size(); ++r) logs[r].resize(suite.scenarios[r].size());
  const auto start = std::chrono::steady_clock::now();
  {
    ProgressBar bar(options.progress, "eval paper", static_cast<long>(jobs.size()));
    parallel_for(static_cast<int>(jobs.size()), options.threads, [&](int j) {
      const Job& job = jobs[j];
      const auto& spec = suite.spec(job.run);
      logs[job.run][job.trial] = run_scenario_trial(spec, suite.scenarios[job.run][job.trial], job.trial);
      bar.advance(1, spec.task + " / " + spec.driver);
    });
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (options.shard.whole()) {
    write_suite(suite, result, logs, options.seed, options.out, options.root, options.threads);
    return result;
  }
  for (const Job& job : jobs) result.logs.push_back(logs[job.run][job.trial]);
  create_output_folder(options.out);
  write_trials_jsonl(options.out / "trials.jsonl", result.logs);
  write_part_manifest(options.out / "part.json", suite_manifest(suite, result, options.seed, options.root),
                      options.shard, options.root, {{"threads", options.threads}, {"wall_seconds", result.seconds}});
  return result;
}

double PaperCost::cpu_seconds() const {
  double total = 0;
  for (const auto& t : tasks) total += t.cpu_seconds;
  return total;
}

double PaperCost::mine_cpu_seconds() const {
  double total = 0;
  for (const auto& t : tasks) total += t.mine_cpu_seconds;
  return total;
}

PaperCost measure_paper_cost(const PaperSuiteOptions& options, bool timed) {
  PaperSuiteResult result;
  const Suite suite = plan_suite(options.root, options.trials, options.seed, options.tables, options.estimators, result);
  PaperCost cost;
  cost.runs = static_cast<int>(suite.scenarios.size());
  cost.trials_per_cell = result.trials;
  // Trial 0 of every run, timed one at a time on each thread (the first trial of the process loads
  // what every later one reuses, so it runs once untimed).
  std::vector<double> seconds(suite.scenarios.size());
  if (timed && !suite.scenarios.empty()) run_scenario_trial(suite.spec(0), suite.scenarios[0][0], 0);
  if (timed) {
    ProgressBar bar(options.progress, "timing one trial per run", static_cast<long>(seconds.size()));
    parallel_for(static_cast<int>(seconds.size()), options.threads, [&](int r) {
      const auto start = std::chrono::steady_clock::now();
      run_scenario_trial(suite.spec(r), suite.scenarios[r][0], 0);
      seconds[r] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      bar.advance(1, suite.spec(r).task + " / " + suite.spec(r).driver);
    });
  }
  std::map<std::string, size_t> task_of;
  for (size_t r = 0; r < suite.scenarios.size(); ++r)
    if (task_of.emplace(suite.spec(r).task, cost.tasks.size()).second) cost.tasks.push_back({suite.spec(r).task});
  for (const Job& job : suite.jobs(Shard{})) {
    PaperCost::Task& task = cost.tasks[task_of[suite.spec(job.run).task]];
    task.cpu_seconds += seconds[job.run];
    ++task.trials;
  }
  for (const Job& job : suite.jobs(options.shard)) {
    PaperCost::Task& task = cost.tasks[task_of[suite.spec(job.run).task]];
    task.mine_cpu_seconds += seconds[job.run];
    ++task.mine;
  }
  return cost;
}

PaperSuiteResult merge_paper_parts(const Parts& parts, const fs::path& out, const fs::path& root, int threads) {
  check_output_folder(out);
  const nlohmann::json& manifest = parts.manifest;
  const auto number = [&](const char* key) {
    if (!manifest.contains(key) || !manifest[key].is_number_unsigned())
      throw PartError(parts.paths[0].string() + ": its manifest has no " + key);
    return manifest[key].get<uint64_t>();
  };
  const uint64_t seed = number("seed");
  std::vector<std::string> tables;  // a part of an older revision has none: all
  if (manifest.contains("tables")) {
    if (!manifest["tables"].is_array())
      throw PartError(parts.paths[0].string() + ": its manifest's tables is not a list");
    for (const auto& t : manifest["tables"]) {
      if (!t.is_string() || !is_paper_table(t.get<std::string>()))
        throw PartError(parts.paths[0].string() + ": its manifest names an unknown table " + t.dump());
      tables.push_back(t.get<std::string>());
    }
  }
  std::vector<std::string> estimators;  // the extra estimators, when the run had some
  if (manifest.contains("estimators")) {
    if (!manifest["estimators"].is_array())
      throw PartError(parts.paths[0].string() + ": its manifest's estimators is not a list");
    for (const auto& e : manifest["estimators"]) {
      if (!e.is_string()) throw PartError(parts.paths[0].string() + ": its manifest names an estimator " + e.dump());
      estimators.push_back(e.get<std::string>());
    }
  }
  PaperSuiteResult result;
  const Suite suite = plan_suite(root, static_cast<int>(std::min<uint64_t>(number("trials"), 100000)), seed, tables,
                                 estimators, result);
  check_parts_made_here(parts, suite_manifest(suite, result, seed, root), root);
  result.shards = parts.layouts;

  // Each trial to its run and index: it must be one of its part's shard, with its trial's seed,
  // and every one must be there once.
  std::map<std::string, size_t> run_of;
  for (size_t r = 0; r < suite.scenarios.size(); ++r) run_of[suite.key(r)] = r;
  std::vector<std::vector<TrialLog>> logs(suite.scenarios.size());
  std::vector<std::vector<int>> shard_of(suite.scenarios.size());
  for (size_t r = 0; r < logs.size(); ++r) {
    logs[r].resize(suite.scenarios[r].size());
    shard_of[r].assign(suite.scenarios[r].size(), -1);
  }
  const int count = static_cast<int>(parts.paths.size());
  for (int p = 0; p < count; ++p)
    for (const Job& job : suite.jobs(Shard{p, count})) shard_of[job.run][job.trial] = p;
  std::vector<std::vector<bool>> have(suite.scenarios.size());
  for (size_t r = 0; r < logs.size(); ++r) have[r].assign(logs[r].size(), false);
  for (int p = 0; p < count; ++p) {
    const fs::path& part = parts.paths[p];
    for (auto& log : read_trials_jsonl(part / "trials.jsonl")) {
      const std::string key = Suite::run_key(log.task, log.driver, log.condition);
      const auto it = run_of.find(key);
      const std::string trial = "trial " + std::to_string(log.index) + " of " + key;
      if (it == run_of.end() || log.index < 0 || log.index >= static_cast<int>(logs[it->second].size()))
        throw PartError(part.string() + ": " + trial + " is not in the plan");
      const size_t r = it->second;
      if (shard_of[r][log.index] != p) throw PartError(part.string() + ": " + trial + " is not one of this shard's");
      if (log.seed != suite.scenarios[r][log.index].seed)
        throw PartError(part.string() + ": " + trial + " has another episode seed than the plan's");
      if (have[r][log.index]) throw PartError(part.string() + ": " + trial + " is there twice");
      have[r][log.index] = true;
      logs[r][log.index] = std::move(log);
    }
  }
  for (size_t r = 0; r < logs.size(); ++r)
    for (size_t i = 0; i < have[r].size(); ++i)
      if (!have[r][i])
        throw PartError("trial " + std::to_string(i) + " of " + suite.key(r) + " is in none of the parts");
  for (const auto& layout : parts.layouts) result.seconds += layout.value("wall_seconds", 0.0);
  write_suite(suite, result, logs, seed, out, root, threads);
  return result;
}

}  // namespace set
