// set-inspector eval: measured tables. Today: --suite locomotion (the Policy I table).
#include <iostream>

#include "app/cli.h"
#include "app/commands.h"
#include "common/paths.h"
#include "engine/evaluation/locomotion_suite.h"
#include "engine/evaluation/skill_suite.h"

namespace set::app {

int eval(const Argv& argv) {
  const std::vector<cli::Flag> flags = {
      {"suite", "NAME", "locomotion: the Policy I table; skills: the Policy II table (running jump)", "locomotion"},
      {"estimators", "LIST", "comma-separated drivers, each a column: truth, none", "truth,none"},
      {"trials", "N", "randomized episodes, pushes and falls per estimator", "100"},
      {"seed", "S", "evaluation seed (episode seeds derive from it)", "1"},
      {"threads", "N", "worker threads", "2"},
      {"quiet", "", "no progress bars", ""},
  };
  cli::Args args(flags, argv);
  if (args.help()) {
    std::cout << cli::usage("eval", "Run an evaluation suite and print its table (markdown).", flags);
    return 0;
  }
  const std::string suite = args.str("suite");
  if (suite != "locomotion" && suite != "skills")
    throw cli::UsageError("unknown --suite '" + suite + "' (locomotion, skills)");
  LocomotionSuiteOptions options;
  options.trials = static_cast<int>(args.integer("trials", 1, 100000));
  options.seed = static_cast<uint64_t>(args.integer("seed", 0, 1LL << 62));
  options.threads = static_cast<int>(args.integer("threads", 1, 64));
  options.progress = !args.on("quiet");
  std::vector<std::string> names;
  std::string list = args.str("estimators");
  for (size_t start = 0; start <= list.size();) {
    size_t comma = list.find(',', start);
    std::string name = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (name != "truth" && name != "none") throw cli::UsageError("unknown estimator '" + name + "' (truth, none)");
    names.push_back(name);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  TrialSetup setup;
  setup.engine = load_engine_config(default_root());
  setup.policy = policy_config_for(setup.engine);
  if (suite == "skills") {
    std::vector<SkillSuiteResult> skill_results;
    for (const auto& name : names) {
      setup.estimator = name;
      skill_results.push_back(run_skill_suite(setup, Skill::Jump, options.trials, options.seed, options.threads,
                                              options.progress));
    }
    std::cout << "Policy II table: seed " << options.seed << ", " << options.trials
              << " trials per skill, running at 0.5-1.5 m/s, noise and randomization as configured\n\n"
              << format_skill_table(skill_results);
    return 0;
  }
  std::vector<LocomotionSuiteResult> results;
  for (const auto& name : names) {
    setup.estimator = name;
    results.push_back(run_locomotion_suite(setup, options));
  }
  std::cout << "Policy I table: seed " << options.seed << ", " << options.trials
            << " trials per row, sensor noise and randomization as configured\n\n"
            << format_locomotion_table(results);
  return 0;
}

}  // namespace set::app
