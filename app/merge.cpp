// set-inspector merge: joins the parts of a sharded run into what the unsharded command writes
// (common/shard_parts.h; the commands' merges in engine/lab/).
#include <iostream>

#include "app/cli.h"
#include "app/commands.h"
#include "common/output_path.h"
#include "common/paths.h"
#include "engine/lab/collect/collect_parts.h"
#include "engine/lab/collect/collector.h"
#include "engine/lab/evaluation/paper_suite.h"
#include "engine/lab/evaluation/result_parts.h"

namespace set::app {

namespace {

int run_merge(const cli::Args& args) {
  if (!args.has("out")) throw cli::UsageError("--out PATH: what the unsharded command writes (its --json or --out)");
  if (args.positionals().empty()) throw cli::UsageError("give the parts to merge (PART ...)");
  std::vector<std::filesystem::path> paths(args.positionals().begin(), args.positionals().end());
  const std::filesystem::path out = args.str("out");
  std::string wrote;
  try {
    const Parts parts = read_parts(paths);
    const std::string command = parts.command();
    if (command == "eval --scenario") {
      merge_scenario_parts(parts, out, default_root());
      wrote = out.string() + " and " + trials_log_beside(out).string();
    } else if (command == "eval --suite paper") {
      merge_paper_parts(parts, out, default_root(), static_cast<int>(args.integer("threads", 1, 64)));
      wrote = (out / "report.md").string() + ", results.json, trials.jsonl and the figures";
    } else if (command == "collect") {
      if (std::filesystem::exists(out)) throw cli::UsageError("--out: " + out.string() + " exists already");
      const CollectOptions options = collect_options_of(parts, default_root());
      DatasetWriter writer(out, false);
      const CollectSetup setup = load_collect_setup(default_root());
      merge_collect_parts(parts, options, setup, writer);
      wrote = out.string() + " (the dataset)";
    } else {
      throw cli::UsageError(paths[0].string() + ": a part of '" + command + "', which merge does not know");
    }
  } catch (const OutputPathError& e) {
    throw cli::UsageError(std::string("--out: ") + e.what());
  } catch (const PartError& e) {
    throw cli::UsageError(e.what());
  }
  std::cerr << "merged " << paths.size() << " parts into " << wrote << "\n";
  return 0;
}

}  // namespace

cli::Command merge_command() {
  return {"merge",
          "Join the parts of a sharded run into the unsharded command's output.",
          "Join the parts that shards (--shard I/N) wrote into exactly what the unsharded command writes:\n"
          "  eval --scenario ... --json PART.json (with PART.trials.jsonl)  ->  --out FILE (results.json)\n"
          "  eval --suite paper --out PARTDIR                               ->  --out DIR (the report)\n"
          "  collect ... --out PARTDIR                                      ->  --out DIR (the dataset)\n"
          "The parts must come from one command (the same arguments, configs, weights and source revision)\n"
          "and hold every shard 0..N-1 once; otherwise the foreign, doubled or missing part is named. Only\n"
          "the lines that state wall time or the shard layout differ from the unsharded run.\n"
          "example: set-inspector merge --out jump.json part-0.json part-1.json part-2.json part-3.json",
          {{"out", "PATH", "what to write: the unsharded command's --json FILE or --out DIR", ""},
           cli::threads_flag("threads for the paper suite's merge (it replays one trial per task for the traces)",
                             "2")},
          run_merge,
          "PART..."};
}

}  // namespace set::app
