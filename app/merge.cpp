// set-inspector merge: joins the parts of a sharded evaluation into what the unsharded command
// writes (engine/lab/evaluation/result_parts.h).
#include <iostream>

#include "app/cli.h"
#include "app/commands.h"
#include "common/output_path.h"
#include "common/paths.h"
#include "engine/lab/evaluation/result_parts.h"

namespace set::app {

namespace {

int run_merge(const cli::Args& args) {
  if (!args.has("out")) throw cli::UsageError("--out FILE: the results.json to write");
  if (args.positionals().empty()) throw cli::UsageError("give the parts to merge (PART.json ...)");
  std::vector<std::filesystem::path> parts(args.positionals().begin(), args.positionals().end());
  const std::filesystem::path out = args.str("out");
  try {
    merge_scenario_parts(parts, out, default_root());
  } catch (const OutputPathError& e) {
    throw cli::UsageError(std::string("--out: ") + e.what());
  } catch (const PartError& e) {
    throw cli::UsageError(e.what());
  }
  std::cerr << "merged " << parts.size() << " parts into " << out.string() << " and "
            << trials_log_beside(out).string() << "\n";
  return 0;
}

}  // namespace

cli::Command merge_command() {
  return {"merge",
          "Join the parts of a sharded evaluation into the unsharded results.",
          "Join the parts that eval --scenario ... --shard I/N --json PART.json wrote (each with its\n"
          "PART.trials.jsonl) into the results.json and trial log the unsharded command writes, byte for\n"
          "byte. The parts must come from one command (the same arguments, scenario and source revision)\n"
          "and hold every shard 0..N-1 once; otherwise the foreign, doubled or missing part is named.\n"
          "example: set-inspector merge --out jump.json part-0.json part-1.json part-2.json part-3.json",
          {{"out", "FILE", "the results.json to write (its trial log goes beside it, .trials.jsonl)", ""}},
          run_merge,
          "PART.json..."};
}

}  // namespace set::app
