// set-inspector exposure: the exposure-bias table, teacher-forced against autoregressive error per
// SET variant and the MLP (engine/lab/scaling/exposure_study.h).
#include <cstdio>

#include "app/cli.h"
#include "app/commands.h"
#include "app/study_flags.h"
#include "engine/lab/scaling/exposure_study.h"

namespace set::app {

namespace {

std::vector<cli::Flag> exposure_flags() {
  std::vector<cli::Flag> flags = study_flags();
  flags.insert(flags.begin() + 2,
               {"episodes", "N",
                "training episodes of every method, the first of the draw (default: all but the test episodes)", ""});
  return flags;
}

int run_exposure(const cli::Args& args) {
  ExposureOptions o;
  o.study = study_options(args);
  if (args.has("episodes")) args.read("episodes", o.episodes, 3, 100'000'000);
  o.command = command_line("exposure", args, exposure_flags());
  ExposureResult r;
  if (!run_study(o.study, [&] {
        r = run_exposure_study(o);
        return r.finished;
      }))
    return 130;
  std::printf("wrote %s and %s (%zu jobs run by this command)\n", r.table.string().c_str(), r.csv.string().c_str(),
              r.jobs_run.size());
  return 0;
}

}  // namespace

cli::Command exposure_command() {
  return {"exposure",
          "The exposure-bias table: teacher-forced against autoregressive error per SET variant and the MLP.",
          "Trains, on the same episodes and with the same budget, SET with feedback noise std 0, 0.1,\n"
          "0.3 and 1.0 (configs/training/set.json), SET unrolled (set-unroll.json), SET without\n"
          "feedback (set-nofeedback.json), the purely teacher-forced set-tf (set-tf.json) and the MLP\n"
          "(mlp.json), and scores each on the same held-out test episodes teacher-forced (the truth\n"
          "fed back) and autoregressive (its own outputs fed back, as at a tick), with the gap and its\n"
          "paired bootstrap interval. Writes exposure.md and exposure.csv into --out. The episode\n"
          "draw, the jobs and the re-run are those of `scaling`: the same --seed draws the same test\n"
          "episodes; a re-run skips finished jobs and resumes a cut-off training.",
          exposure_flags(), run_exposure};
}

}  // namespace set::app
