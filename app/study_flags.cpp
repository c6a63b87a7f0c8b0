#include "app/study_flags.h"

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "common/output_path.h"
#include "app/stop_signals.h"
#include "common/paths.h"
#include "common/text.h"

namespace set::app {

std::vector<cli::Flag> study_flags() {
  return {
      {"data", "DIR[,DIR2...]", "truth-driven datasets (from collect), concatenated", ""},
      {"out", "DIR", "the study's folder: its jobs, weights, subsets and tables (a re-run continues it)", ""},
      {"test-episodes", "N",
       "episodes held out for scoring, the same for every size and method (default: a tenth of the episodes, 1 to 200)",
       ""},
      cli::seed_flag("the seed of the episode draw (test episodes and nested subsets) and of the bootstrap", "1"),
      {"steps", "N", "optimizer steps of every training, whatever the model and size", "2000"},
      {"patience", "P",
       "the plateau stop: end a training after P validations in a row without an improvement over --min-delta (0: "
       "off)",
       "4"},
      {"min-delta", "D", "the plateau stop's least improvement of the validation loss (normalized MSE)", "0"},
      cli::threads_flag("worker threads of training and trials (the results are the same for any count)", "2"),
      cli::quiet_flag(),
  };
}

StudyOptions study_options(const cli::Args& args) {
  StudyOptions o;
  o.root = default_root();
  if (args.str("data").empty()) throw cli::UsageError("--data DIR[,DIR2...] is required");
  for (const auto& d : cli::split_list(args.str("data"), "--data")) o.data.emplace_back(d);
  if (args.str("out").empty()) throw cli::UsageError("--out DIR is required");
  o.out = args.str("out");
  try {
    check_output_folder(o.out);
  } catch (const OutputPathError& e) {
    throw cli::UsageError(std::string("--out: ") + e.what());
  }
  if (args.has("test-episodes")) args.read("test-episodes", o.test_episodes, 1, 1'000'000);
  args.read("seed", o.seed, 0, 2'000'000'000);
  args.read("steps", o.budget.steps, 1, 10'000'000);
  args.read("patience", o.budget.patience, 0, 1'000'000);
  args.read("min-delta", o.budget.min_delta, 0.0, 1e6);
  args.read("threads", o.budget.threads, 1, 64);
  if (!args.on("quiet")) o.log = [](const std::string& line) { std::cerr << line << "\n"; };
  return o;
}

std::string command_line(const std::string& name, const cli::Args& args, const std::vector<cli::Flag>& flags) {
  std::string line = "set-inspector " + name;
  for (const auto& f : flags) {
    if (!args.given(f.name) || f.name == "quiet" || f.name == "threads") continue;
    line += " --" + f.name;
    if (!f.value_name.empty()) line += " " + args.str(f.name);
  }
  return line;
}

bool run_study(StudyOptions& study, const std::function<bool()>& run) {
  const StopSignals stop_signals;
  study.stop = [] { return stop_requested().load(); };
  bool finished = false;
  try {
    finished = run();
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
  }
  if (!finished)
    std::printf("stopped; the finished jobs and the training state are kept in %s: the same command continues\n",
                study.out.string().c_str());
  return finished;
}

}  // namespace set::app
