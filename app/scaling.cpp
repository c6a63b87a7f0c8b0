// set-inspector scaling: the data-scaling study of SET against the MLP (engine/lab/scaling/).
#include <cstdio>
#include <iostream>

#include "app/cli.h"
#include "app/commands.h"
#include "app/study_flags.h"
#include "engine/lab/scaling/scaling_study.h"

namespace set::app {

namespace {

std::vector<cli::Flag> scaling_flags() {
  std::vector<cli::Flag> flags = study_flags();
  flags.insert(flags.begin() + 2,
               {"sizes", "N1,N2,...",
                "training episodes of each size, ascending (e.g. 100,300,1000,3000); each at most what the data "
                "holds beside the test episodes",
                ""});
  flags.push_back({"trials", "N", "in-loop trials per scenario and model (0: no in-loop scoring)", "10"});
  flags.push_back(
      {"scenarios", "LIST", "the in-loop scenarios (configs/scenarios/NAME.json); default: the data's tasks", ""});
  flags.push_back({"eval-seed", "S", "the in-loop trials' evaluation seed (as eval --seed)", "1"});
  flags.push_back({"set-config", "FILE", "SET's training config (default configs/training/set.json)", ""});
  flags.push_back({"mlp-config", "FILE", "the MLP's training config (default configs/training/mlp.json)", ""});
  return flags;
}

std::vector<int> sizes_flag(const cli::Args& args) {
  if (args.str("sizes").empty()) throw cli::UsageError("--sizes N1,N2,... is required (e.g. 100,300,1000,3000)");
  std::vector<int> sizes;
  for (const auto& item : cli::split_list(args.str("sizes"), "--sizes")) {
    size_t used = 0;
    long long n = -1;
    try {
      n = std::stoll(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || n < 1 || n > 100'000'000)
      throw cli::UsageError("--sizes: '" + item + "' is not a whole number of episodes of at least 1");
    if (!sizes.empty() && n <= sizes.back())
      throw cli::UsageError("--sizes: must ascend, each once (" + std::to_string(sizes.back()) + " before " + item +
                            ")");
    sizes.push_back(static_cast<int>(n));
  }
  if (sizes.size() < 2) throw cli::UsageError("--sizes: give at least two sizes (a trend needs two points)");
  return sizes;
}

int run_scaling(const cli::Args& args) {
  ScalingOptions o;
  o.sizes = sizes_flag(args);
  o.study = study_options(args);
  args.read("trials", o.study.in_loop.trials, 0, 100'000);
  args.read("eval-seed", o.study.in_loop.seed, 0, 1LL << 62);
  if (args.has("scenarios")) o.study.in_loop.tasks = cli::split_list(args.str("scenarios"), "--scenarios");
  if (args.has("set-config")) o.set_config = args.str("set-config");
  if (args.has("mlp-config")) o.mlp_config = args.str("mlp-config");
  o.command = command_line("scaling", args, scaling_flags());
  ScalingResult r;
  if (!run_study(o.study, [&] {
        r = run_scaling_study(o);
        return r.finished;
      }))
    return 130;
  std::printf("wrote %s, %s and %s (%zu jobs run by this command)\n", r.table.string().c_str(), r.csv.string().c_str(),
              r.figure.string().c_str(), r.jobs_run.size());
  return 0;
}

}  // namespace

cli::Command scaling_command() {
  return {"scaling", "The data-scaling study: SET against the MLP trained on nested subsets of each size.",
          "Draws held-out test episodes and nested training subsets from truth-driven datasets (one\n"
          "seeded shuffle), trains SET and the MLP at each size with the same budget (--steps for\n"
          "every size and model, the plateau stop of --patience), and scores each best checkpoint on\n"
          "the test episodes in shadow (autoregressive, whole episodes and skill rows) and in the loop\n"
          "(--trials per scenario, the model driving the policy), with paired bootstrap intervals of\n"
          "SET - MLP per size. Writes scaling.md, scaling.csv and scaling.png into --out.\n\n"
          "Every (size, model) training is its own job in --out/jobs/ with its weights and scores; a\n"
          "re-run of the same command skips finished jobs and resumes a cut-off training, and ends\n"
          "with the same tables. SIGINT/SIGTERM (Ctrl-C) stop it after the current training step\n"
          "(exit status 130). Sizes above what the data holds are refused before any work.",
          scaling_flags(), run_scaling};
}

}  // namespace set::app
