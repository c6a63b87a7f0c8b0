// set-inspector eval: measured tables. --suite locomotion (Policy I), --suite skills (Policy II),
// --suite paper (the paper's tables and figures, into a report directory), and --scenario FILE for
// custom runs: each listed estimator drives N trials drawn from the scenario template, every
// listed estimator scored in shadow on each run.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app/cli.h"
#include "app/commands.h"
#include "app/condition.h"
#include "app/policy_flag.h"
#include "common/config_reader.h"
#include "common/output_path.h"
#include "common/paths.h"
#include "common/progress_bar.h"
#include "common/text.h"
#include "engine/lab/evaluation/eval_results.h"
#include "engine/lab/evaluation/locomotion_suite.h"
#include "engine/lab/evaluation/paper_plan.h"
#include "engine/lab/evaluation/paper_suite.h"
#include "engine/lab/evaluation/plots.h"
#include "engine/lab/evaluation/result_parts.h"
#include "engine/lab/evaluation/scenario_eval.h"
#include "engine/lab/evaluation/scenario_report.h"
#include "engine/lab/evaluation/scenario_run.h"
#include "engine/lab/evaluation/skill_suite.h"
#include "engine/lab/evaluation/speed_sweep.h"
#include "engine/policy/skill_table.h"
#include "engine/robot/estimator_factory.h"
#include "engine/scenario/scenario.h"

namespace set::app {

namespace {

// " 1 thread", " 2 threads"
std::string threads_text(int threads) {
  return " " + std::to_string(threads) + (threads == 1 ? " thread" : " threads");
}

std::string hours(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", seconds / 3600);
  return text;
}

Shard shard_flag(const cli::Args& args) {
  try {
    return parse_shard(args.str("shard"));
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(std::string("--shard: ") + e.what());
  }
}

// --estimators: each name loads (its notes on stderr), none listed twice.
void check_estimators_flag(const std::vector<std::string>& names, const std::filesystem::path& root) {
  for (const auto& name : names) {
    if (std::count(names.begin(), names.end(), name) > 1)
      throw cli::UsageError("--estimators: '" + name + "' is listed twice");
    if (is_builtin_estimator(name)) continue;
    try {
      for (const auto& note : make_estimator(name, root).notes) std::cerr << "note: " << note << "\n";
    } catch (const EstimatorError& e) {
      throw cli::UsageError(std::string("--estimators: ") + e.what());
    }
  }
}

// The run --scenario describes: the template, policy, condition, trials, seed, estimators and shard.
ScenarioRunSpec scenario_spec_flags(const cli::Args& args, const std::filesystem::path& root,
                                    const std::filesystem::path& file) {
  ScenarioRunSpec spec;
  spec.engine = load_engine_config(root);
  spec.policy = policy_config_for(spec.engine);
  spec.policy_name = apply_policy_flag(args, root, spec.policy);
  try {
    spec.scenario = read_scenario_json(file);
  } catch (const ScenarioError& e) {
    throw cli::UsageError(std::string("--scenario: ") + e.what());
  }
  const std::string condition = apply_condition(args, root, spec.engine);
  spec.condition = condition;
  spec.source = file.string();
  spec.task = scenario_task_name(spec.scenario, file);
  args.read("trials", spec.trials, 1, 100000);
  args.read("seed", spec.seed, 0, 1LL << 62);
  spec.estimators =
      cli::split_list(args.has("estimators") ? args.str("estimators") : "set,mlp,kf,truth,none", "--estimators");
  spec.teacher_forced = args.on("teacher-forced");
  check_estimators_flag(spec.estimators, root);
  return spec;
}

// --json OUT, checked ("" when not given).
std::filesystem::path json_flag(const cli::Args& args) {
  const std::filesystem::path json_out = args.has("json") ? args.str("json") : "";
  if (!json_out.empty()) {
    try {
      check_results_output(json_out);
    } catch (const OutputPathError& e) {
      throw cli::UsageError(std::string("--json: ") + e.what());
    }
  }
  return json_out;
}

void print_scenario_check(const ScenarioRunSpec& spec, int mine) {
  std::cout << "eval --scenario --check: " << spec.trials << " trials x " << spec.estimators.size() << " drivers";
  if (!spec.shard.whole())
    std::cout << "; shard " << spec.shard.text() << ": " << mine << " x " << spec.estimators.size();
  std::cout << ". The flags, scenario, weights and output are fine.\n";
}

void print_scenario_plan(const ScenarioRunSpec& spec, int mine, int threads) {
  const double per_trial = time_one_trial(spec);
  const double all = per_trial * spec.trials * static_cast<double>(spec.estimators.size());
  std::cout << "eval --scenario --plan: " << spec.trials << " trials x " << spec.estimators.size() << " drivers, "
            << format_duration(per_trial) << " per trial timed here on 1 thread: " << hours(all) << " CPU-hours, about "
            << format_duration(all / threads) << " here with" << threads_text(threads) << ".\n";
  if (!spec.shard.whole())
    std::cout << "Shard " << spec.shard.text() << ": " << mine * spec.estimators.size() << " trials, about "
              << format_duration(per_trial * mine * static_cast<double>(spec.estimators.size()) / threads) << ".\n";
}

int eval_scenario(const cli::Args& args, const std::filesystem::path& root) {
  const std::filesystem::path file = resolve_scenario(args.str("scenario"), root);
  ScenarioRunSpec spec = scenario_spec_flags(args, root, file);
  const int threads = static_cast<int>(args.integer("threads", 1, 64));
  if (args.has("shard")) {
    spec.shard = shard_flag(args);
    if (!args.has("json")) throw cli::UsageError("--shard needs --json PART.json (the part that merge reads)");
  }
  const std::filesystem::path json_out = json_flag(args);
  try {
    trial_scenarios(spec);  // a bad template or a skill the policy lacks fails before anything runs
  } catch (const ScenarioError& e) {
    throw cli::UsageError(std::string("--scenario: ") + e.what());
  }
  const int mine = static_cast<int>(spec.shard.items(spec.trials).size());
  if (args.on("check")) {
    print_scenario_check(spec, mine);
    return 0;
  }
  if (args.on("plan")) {  // one trial of the first driver timed: every driver scores the same estimators
    print_scenario_plan(spec, mine, threads);
    return 0;
  }
  const std::vector<TrialLog> logs = run_each_driver(spec, threads, !args.on("quiet"));
  if (!spec.shard.whole()) {
    write_scenario_part(json_out, spec, file.string(), root, logs);
    std::cerr << "wrote part " << spec.shard.text() << " (" << logs.size() << " trials) to " << json_out.string()
              << " and " << trials_log_beside(json_out).string() << "; join the parts with set-inspector merge\n";
    return 0;
  }
  const std::vector<RunResult> runs = scenario_runs(logs, spec.estimators, spec.task, spec.seed, spec.trials);
  std::cout << scenario_report(file.string(), spec, runs, logs);
  if (!json_out.empty()) {
    write_results(json_out, scenario_results(file.string(), spec.seed, spec.trials, spec.estimators, runs, root), logs);
    std::cerr << "wrote " << json_out.string() << " and " << trials_log_beside(json_out).string() << "\n";
  }
  return 0;
}

void print_paper_cost(const PaperCost& cost, const PaperSuiteOptions& options, bool timed) {
  int trials = 0, mine = 0;
  for (const auto& t : cost.tasks) trials += t.trials, mine += t.mine;
  if (!timed) {
    std::cout << "eval --suite paper --check: N = " << cost.trials_per_cell << " trials per cell, " << cost.runs
              << " runs, " << trials << " trials";
    if (!options.shard.whole()) std::cout << "; shard " << options.shard.text() << ": " << mine << " trials";
    std::cout << ". The flags, configs, weights and output are fine.\n";
    return;
  }
  std::cout << "eval --suite paper --plan: N = " << cost.trials_per_cell << " trials per cell, " << cost.runs
            << " runs, " << trials << " trials; trial 0 of each run timed here:\n\n"
            << "| task | trials | s per trial | CPU-hours |\n| --- | --- | --- | --- |\n";
  for (const auto& t : cost.tasks) {
    char line[160];
    std::snprintf(line, sizeof line, "| %s | %d | %.2f | %s |\n", t.name.c_str(), t.trials,
                  t.cpu_seconds / std::max(1, t.trials), hours(t.cpu_seconds).c_str());
    std::cout << line;
  }
  std::cout << "\nIn all " << hours(cost.cpu_seconds()) << " CPU-hours: about "
            << format_duration(cost.cpu_seconds() / options.threads) << " here with" << threads_text(options.threads)
            << ".\n";
  if (!options.shard.whole())
    std::cout << "Shard " << options.shard.text() << ": " << mine << " trials, about "
              << format_duration(cost.mine_cpu_seconds() / options.threads) << " with" << threads_text(options.threads)
              << " (each shard about the same); the merge replays one trial per task and draws the figures.\n";
}

int eval_paper(const cli::Args& args, const std::filesystem::path& root) {
  if (!args.has("out")) throw cli::UsageError("--suite paper needs --out DIR (report.md, results.json, figures)");
  PaperSuiteOptions options;
  if (args.has("shard")) options.shard = shard_flag(args);
  options.root = root;
  options.out = args.str("out");
  options.trials = args.has("trials") ? static_cast<int>(args.integer("trials", 1, 100000)) : 0;
  args.read("seed", options.seed, 0, 1LL << 62);
  args.read("threads", options.threads, 1, 64);
  options.progress = !args.on("quiet");
  if (args.has("tables")) {
    for (const auto& t : split(args.str("tables"), ',')) {
      if (!is_paper_table(t))
        throw cli::UsageError("--tables: unknown table '" + t + "' (" + join(paper_tables()) + ")");
      if (std::find(options.tables.begin(), options.tables.end(), t) == options.tables.end())
        options.tables.push_back(t);
    }
  }
  if (args.has("estimators")) {  // beside the registry's kinds: each must load now, not hours later
    options.estimators = cli::split_list(args.str("estimators"), "--estimators");
    const std::vector<DriverRow> rows = paper_drivers();
    for (const auto& name : options.estimators)
      for (const auto& row : rows)
        if (row.kind == name) throw cli::UsageError("--estimators: '" + name + "' is a row of the suite already");
    check_estimators_flag(options.estimators, root);
  }
  try {
    check_output_folder(options.out);  // run_paper_suite checks it too; here it is a usage error
  } catch (const OutputPathError& e) {
    throw cli::UsageError(std::string("--out: ") + e.what());
  }
  if (args.on("plan") || args.on("check")) {
    print_paper_cost(measure_paper_cost(options, args.on("plan")), options, args.on("plan"));
    return 0;
  }
  PaperSuiteResult r = run_paper_suite(options);
  if (!options.shard.whole()) {
    std::cout << "eval --suite paper, shard " << options.shard.text() << ": " << r.logs.size()
              << " trials (N = " << r.trials << " per cell) in " << format_duration(r.seconds) << "; wrote the part to "
              << options.out.string() << " (part.json, trials.jsonl); join the parts with set-inspector merge\n";
    return 0;
  }
  std::cout << "eval --suite paper: " << r.logs.size() << " trials (N = " << r.trials << " per cell) in "
            << format_duration(r.seconds) << "; wrote " << (options.out / "report.md").string() << ", results.json, "
            << "trials.jsonl and the figures\n";
  return 0;
}

// --skills: the skills named, those the configs give the policy (the others skipped with a note).
std::vector<Skill> skills_flag(const cli::Args& args, const TrialSetup& setup) {
  std::vector<Skill> skills;
  const Policy policy(setup.policy);
  for (const auto& wanted : cli::split_list(args.str("skills"), "--skills")) {
    const std::optional<Skill> skill = skill_from_name(wanted);
    if (!skill) throw cli::UsageError("unknown skill '" + wanted + "' in --skills (" + join(skill_names()) + ")");
    if (!policy.skill_available(*skill)) {
      std::cerr << "set-inspector eval: skipping " << wanted << ": configs/skills/" << wanted
                << ".json does not exist\n";
      continue;
    }
    skills.push_back(*skill);
  }
  return skills;
}

// --suite speeds: each skill at each sweep speed; the table on stdout, or with --out DIR the
// table and its figure there (skill-speeds.md, skill-speeds.png).
int eval_speeds(const cli::Args& args, const std::filesystem::path& root, TrialSetup setup,
                const std::vector<std::string>& names, const LocomotionSuiteOptions& options) {
  const std::filesystem::path dir = args.has("out") ? args.str("out") : "";
  const std::filesystem::path table = dir / "skill-speeds.md", figure = dir / "skill-speeds.png";
  if (!dir.empty()) {
    try {
      check_results_output(table);
      check_results_output(figure);
    } catch (const OutputPathError& e) {
      throw cli::UsageError(std::string("--out: ") + e.what());
    }
  }
  const SkillSuiteConfig& config = skill_suite_config(root);
  std::vector<SpeedSweep> sweeps;
  for (const Skill skill : skills_flag(args, setup))
    for (const auto& name : names) {
      setup.estimator = name;
      sweeps.push_back(run_speed_sweep(setup, skill, config.sweep_speeds, options.trials, options.seed, options.threads,
                                       options.progress));
    }
  std::ostringstream text;
  text << "Skill success against the running speed at the request: `set-inspector eval --suite speeds --skills "
       << args.str("skills") << " --estimators " << join(names, ",") << " --trials " << options.trials << " --seed "
       << options.seed << "`, " << options.trials
       << " trials per cell (the same trial seeds at every speed), requested at " << config.request_at[0] << "-"
       << config.request_at[1] << " s, noise and randomization as configured; successes / trials [Wilson 95 %].\n\n"
       << format_speed_sweeps(sweeps);
  if (dir.empty()) {
    std::cout << text.str();
    return 0;
  }
  std::ofstream(table) << "# Skills at each running speed\n\n"
                       << text.str() << "\n![success against speed](skill-speeds.png)\n";
  plot_speed_sweeps(figure, sweeps, config.success_bar);
  std::cerr << "wrote " << table.string() << " and " << figure.string() << "\n";
  return 0;
}

}  // namespace

namespace {

int run_eval(const cli::Args& args) {
  const std::filesystem::path root = default_root();
  if (args.has("scenario") && args.has("suite")) throw cli::UsageError("give --suite or --scenario, not both");
  if (args.on("plan") && args.on("check")) throw cli::UsageError("give --plan or --check, not both");
  if (args.has("scenario")) {
    args.refuse_given({"skills", "out"}, "with --scenario");
    if (!args.has("trials")) throw cli::UsageError("--scenario needs --trials N");
    return eval_scenario(args, root);
  }
  const std::string suite = args.has("suite") ? args.str("suite") : "locomotion";
  if (suite != "locomotion" && suite != "skills" && suite != "speeds" && suite != "paper")
    throw cli::UsageError("unknown --suite '" + suite + "' (locomotion, skills, speeds, paper)");
  if (suite != "locomotion")
    args.refuse_given({"policy"}, "with --suite " + suite + " (for --suite locomotion and --scenario)");
  if (suite == "paper") {
    args.refuse_given({"json", "teacher-forced", "condition"}, "with --suite paper (they are for --scenario)");
    args.refuse_given({"skills"}, "with --suite paper (configs/evaluation/paper.json names them)");
    return eval_paper(args, root);
  }
  args.refuse_given({"json", "teacher-forced", "condition"}, "with --suite " + suite + " (they are for --scenario)");
  if (suite != "speeds") args.refuse_given({"out"}, "with --suite " + suite + " (it is for --suite paper, speeds)");
  args.refuse_given({"tables"}, "with --suite " + suite + " (for --suite paper)");
  args.refuse_given({"shard", "plan", "check"}, "with --suite " + suite + " (for --suite paper and --scenario)");
  if (suite == "locomotion") args.refuse_given({"skills"}, "with --suite locomotion");
  LocomotionSuiteOptions options;
  options.trials = args.has("trials")  ? static_cast<int>(args.integer("trials", 1, 100000))
                   : suite == "speeds" ? 50
                                       : 100;
  args.read("seed", options.seed, 0, 1LL << 62);
  args.read("threads", options.threads, 1, 64);
  options.progress = !args.on("quiet");
  std::vector<std::string> names = cli::split_list(args.has("estimators") ? args.str("estimators")
                                                   : suite == "speeds"    ? "truth"
                                                                          : "truth,none",
                                                   "--estimators");
  for (const auto& name : names)
    if (name != "truth" && name != "none") throw cli::UsageError("unknown estimator '" + name + "' (truth, none)");
  TrialSetup setup = load_trial_setup(root);
  const std::string policy_name = apply_policy_flag(args, root, setup.policy);
  if (suite == "speeds") return eval_speeds(args, root, setup, names, options);
  if (suite == "skills") {
    std::vector<SkillSuiteResult> skill_results;
    for (const Skill skill : skills_flag(args, setup)) {
      for (const auto& name : names) {
        setup.estimator = name;
        skill_results.push_back(
            run_skill_suite(setup, skill, options.trials, options.seed, options.threads, options.progress));
      }
    }
    const SkillSuiteConfig& config = skill_suite_config(root);
    std::cout << "Policy II table: seed " << options.seed << ", " << options.trials << " trials per skill, running at "
              << config.run_speed[0] << "-" << config.run_speed[1] << " m/s, noise and randomization as configured\n\n"
              << format_skill_table(config, trial_rules(root), skill_results);
    return 0;
  }
  std::vector<LocomotionSuiteResult> results;
  for (const auto& name : names) {
    setup.estimator = name;
    results.push_back(run_locomotion_suite(setup, options));
  }
  std::cout << "Policy I table: policy " << policy_name << ", seed " << options.seed << ", " << options.trials
            << " trials per row, sensor noise and randomization as configured\n\n"
            << format_locomotion_table(locomotion_suite_config(root), trial_rules(root), results);
  return 0;
}

}  // namespace

cli::Command eval_command() {
  return {
      "eval",
      "Run an evaluation suite: the Policy I (locomotion) or Policy II (skills) table.",
      "Run an evaluation suite and print its table (markdown), write the paper report, or run\n"
      "a scenario template with each listed estimator driving.\n"
      "examples: set-inspector eval --suite paper --out eval-report\n"
      "          set-inspector eval --scenario jump --estimators set,mlp,kf,truth,none "
      "--trials 20 --seed 1 --json jump.json",
      {
          {"suite", "NAME",
           "locomotion: the Policy I table; skills: the Policy II table (" + join(skill_names()) +
               "); speeds: each skill's success at each running speed (configs/evaluation/skills.json "
               "sweep_speeds); paper: the paper's tables and figures into --out DIR",
           ""},
          {"scenario", "FILE", "a scenario template (or a name in configs/scenarios/): custom runs, see docs/evaluation.md", ""},
          {"estimators", "LIST",
           "comma-separated estimators, each driving one run (suites locomotion, skills, speeds: truth, none; default "
           "truth,none, speeds: truth. "
           "--scenario: any estimator; default set,mlp,kf,truth,none, all also scored in shadow; --suite paper: "
           "estimators beside its own (e.g. torch:MODULE.pt), each a row of Tables I and III and a shadow of Table II)",
           ""},
          {"skills", "LIST", "--suite skills, speeds: the skills to measure (those without a config are skipped)",
           join(skill_names(), ",")},
          {"trials", "N",
           "trials per driver (suites locomotion, skills: 100; speeds: 50 per speed; paper: "
           "configs/evaluation/paper.json)",
           ""},
          cli::seed_flag("evaluation seed (episode seeds and drawn scenario values derive from it)", "1"),
          cli::threads_flag("worker threads", "2"),
          {"json", "OUT", "--scenario: write results.json there (and the per-trial logs beside it, .trials.jsonl)", ""},
          {"out", "DIR",
           "--suite paper: the report directory; --suite speeds: where skill-speeds.md and skill-speeds.png go "
           "(default: "
           "the table on stdout)",
           ""},
          {"tables", "LIST",
           "--suite paper: only these tables, comma-separated: I (walking, the model-based controller), I-learned "
           "(walking, the learned policies, Fig. 3), II (jump tasks in shadow, Fig. 4), III (success under stress, "
           "reset); default all",
           ""},
          {"teacher-forced", "", "--scenario: also score each SET teacher-forced (NAME/tf)", ""},
          condition_flag("--scenario: "),
          policy_flag(),
          {"shard", "I/N",
           "--scenario, --suite paper: run only every N-th trial from the I-th (each with its unsharded seed) and "
           "write them as a part to --json FILE or --out DIR; set-inspector merge joins the parts into the unsharded "
           "output",
           ""},
          {"plan", "",
           "--suite paper, --scenario: print what the run (or the shard) costs, from trial 0 of each run timed here, "
           "and stop",
           ""},
          {"check", "",
           "--suite paper, --scenario: check the flags, configs, weights and output, print the trial counts, and stop",
           ""},
          cli::quiet_flag(),
      },
      run_eval};
}

}  // namespace set::app
