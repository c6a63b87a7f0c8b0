#include "engine/lab/evaluation/paper_suite.h"

#include <chrono>
#include <fstream>

#include "common/config_reader.h"
#include "common/output_path.h"
#include "engine/lab/evaluation/paper_plan.h"
#include "engine/lab/evaluation/paper_report.h"
#include "engine/lab/evaluation/plots.h"
#include "engine/lab/evaluation/trials.h"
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

PaperSuiteResult run_paper_suite(const PaperSuiteOptions& options) {
  check_output_folder(options.out);  // before hours of trials, not after
  const PaperConfig paper = load_paper_config(options.root / "configs" / "evaluation" / "paper.json");
  PaperSuiteResult result;
  result.trials = options.trials > 0 ? options.trials : paper.trials;
  PaperPlan plan = plan_paper_suite(options.root, paper, result.trials, options.seed);
  result.plan = plan.runs;
  result.notes = plan.notes;
  result.resolved = plan.resolved;
  result.provenance = provenance_of(plan.all_estimators, options.root);

  // Every trial of every run is one job, so both cores stay busy to the end.
  struct Job {
    int run, trial;
  };
  std::vector<std::vector<Scenario>> scripts;
  std::vector<int> run_of_plan;
  std::vector<Job> jobs;
  for (size_t p = 0; p < plan.runs.size(); ++p) {
    if (!plan.runs[p].unavailable.empty()) continue;
    run_of_plan.push_back(static_cast<int>(p));
    scripts.push_back(trial_scenarios(plan.runs[p].spec));
    for (int i = 0; i < plan.runs[p].spec.trials; ++i) jobs.push_back({static_cast<int>(scripts.size()) - 1, i});
  }
  std::vector<std::vector<TrialLog>> logs(scripts.size());
  for (size_t r = 0; r < scripts.size(); ++r) logs[r].resize(scripts[r].size());
  const auto start = std::chrono::steady_clock::now();
  {
    ProgressBar bar(options.progress, "eval paper", static_cast<long>(jobs.size()));
    parallel_for(static_cast<int>(jobs.size()), options.threads, [&](int j) {
      const Job& job = jobs[j];
      const auto& spec = plan.runs[run_of_plan[job.run]].spec;
      logs[job.run][job.trial] = run_scenario_trial(spec, scripts[job.run][job.trial], job.trial);
      bar.advance(1, spec.task + " / " + spec.driver);
    });
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (size_t r = 0; r < logs.size(); ++r) {
    const auto& spec = plan.runs[run_of_plan[r]].spec;
    result.runs.push_back(summarize_run(logs[r], spec.driver, spec.task, spec.seed, spec.condition));
    result.logs.insert(result.logs.end(), logs[r].begin(), logs[r].end());
  }

  std::error_code ec;
  fs::create_directory(options.out, ec);
  if (ec) throw std::runtime_error(options.out.string() + ": cannot create the output directory: " + ec.message());
  write_trials_jsonl(options.out / "trials.jsonl", result.logs);

  // Traces: trial 0 of each truth-driven nominal run, replayed with the trace on.
  std::vector<std::string> figures;
  for (size_t r = 0; r < logs.size(); ++r) {
    const auto& spec = plan.runs[run_of_plan[r]].spec;
    if (spec.driver != "truth" || spec.condition != "nominal") continue;
    Trace trace;
    run_scenario_trial(spec, scripts[r][0], 0, &trace);
    const std::string name = "trace-" + spec.task + ".png";
    write_trace_csv(options.out / ("trace-" + spec.task + ".csv"), trace);
    // The headline estimators and the task's own: a dozen variants in one panel hide each other.
    std::vector<std::string> shown = {"kf", "set:" + spec.task, "mlp:" + spec.task};
    for (const std::string kind : {"set", "mlp"})
      if (plan.resolved.count(kind)) shown.push_back(plan.resolved.at(kind));
    plot_trace(options.out / name, trace, spec.task + ": estimated vs true o' (trial 0, truth driving)", shown);
    figures.push_back(name);
    const std::string histogram = "errors-" + spec.task + ".png";
    plot_error_histograms(options.out / histogram, logs[r],
                          spec.task + ": per-tick error histograms (truth driving, shadow, all trials)");
    figures.push_back(histogram);
  }
  const CrossTransfer cross = cross_transfer(result.runs, plan);
  plot_cross_transfer(options.out / "fig4-cross-transfer.png", cross);
  figures.push_back("fig4-cross-transfer.png");

  nlohmann::json runs = nlohmann::json::array();
  for (const auto& run : result.runs) runs.push_back(to_json(run));
  nlohmann::json unavailable = nlohmann::json::array();
  for (const auto& p : plan.runs)
    if (!p.unavailable.empty())
      unavailable.push_back(
          {{"task", p.spec.task}, {"driver", p.spec.driver}, {"condition", p.spec.condition}, {"why", p.unavailable}});
  nlohmann::json results = {{"format", "set-inspector results 1"},
                            {"suite", "paper"},
                            {"seed", options.seed},
                            {"trials", result.trials},
                            {"threads", options.threads},
                            {"wall_seconds", result.seconds},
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
  results.update(result.provenance);
  std::ofstream(options.out / "results.json") << results.dump(2) << "\n";
  std::ofstream report(options.out / "report.md");
  report << paper_report(result, paper, trial_rules(options.root), plan, cross, figures);
  if (!report) throw std::runtime_error("cannot write " + (options.out / "report.md").string());
  return result;
}

}  // namespace set
