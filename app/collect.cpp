// set-inspector collect: roll out the policy (truth driving by default) and write a dataset.
#include <chrono>
#include <cstdio>
#include <iostream>

#include "app/cli.h"
#include "app/commands.h"
#include "app/policy_flag.h"
#include "common/output_path.h"
#include "common/paths.h"
#include "common/progress_bar.h"
#include "common/text.h"
#include "engine/lab/collect/collect_parts.h"
#include "engine/lab/collect/collector.h"
#include "engine/robot/estimator_factory.h"
#include "engine/robot/tasks.h"

namespace set::app {

namespace {

int run_collect(const cli::Args& args) {
  const std::filesystem::path root = default_root();
  CollectOptions options = collect_options(root);  // the design and the defaults of configs/collect.json
  options.task = args.str("task");
  if (!is_task_name(options.task))
    throw cli::UsageError("unknown --task '" + options.task + "' (" + join(task_names()) + ")");
  CollectSetup setup = load_collect_setup(root);
  setup.policy_name = apply_policy_flag(args, root, setup.policy);
  TaskSelection tasks;
  try {
    tasks = select_tasks(options.task, policy_skills(setup.policy));
  } catch (const TaskUnavailable& e) {
    throw cli::UsageError(e.what());
  }
  if (!args.has("episodes")) throw cli::UsageError("--episodes N is required");
  args.read("episodes", options.episodes, 1, 1000000);
  args.read("seed", options.seed, 0, 1LL << 62);
  if (args.has("seconds")) args.read("seconds", options.seconds, 0.1, 3600);
  args.read("threads", options.threads, 1, 64);
  options.progress = !args.on("quiet");
  options.driver = args.str("driver");
  options.imu = args.on("imu");
  options.keep_falls = args.on("keep-falls");
  if (args.has("knockdowns")) args.read("knockdowns", options.design.knockdown_probability, 0.0, 1.0);
  if (args.has("start")) {
    const std::string start_state = args.str("start");
    if (start_state != "stand_up" && start_state != "locomotion")
      throw cli::UsageError("--start must be stand_up or locomotion, not '" + start_state + "'");
    options.stand_up = start_state == "stand_up";
  }
  if (!args.has("out") || args.str("out").empty()) throw cli::UsageError("--out DIR is required");
  try {
    parse_estimator_name(options.driver);
  } catch (const EstimatorError& e) {
    throw cli::UsageError(std::string("--driver: ") + e.what());
  }

  if (options.driver != "truth") {  // fail now, not in the first episode, on missing weights
    if (!is_builtin_estimator(options.driver))
      for (const auto& note : make_estimator(options.driver, setup.engine.root).notes) std::cerr << "note: " << note << "\n";
  }
  try {
    check_output_folder(args.str("out"));  // a bad --out fails here, before any work
  } catch (const OutputPathError& e) {
    throw cli::UsageError(std::string("--out: ") + e.what());
  }
  if (args.has("shard")) {
    try {
      options.shard = parse_shard(args.str("shard"));
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(std::string("--shard: ") + e.what());
    }
    if (args.on("force")) throw cli::UsageError("--force has no effect with --shard (a part is never replaced)");
  }
  if (std::filesystem::exists(args.str("out")) && !args.on("force"))
    throw cli::UsageError("--out: " + args.str("out") + " exists already (choose another, or --force to replace it" +
                          (args.has("shard") ? "; a part is never replaced)" : ")"));
  if (args.on("check")) {
    std::cout << "collect --check: " << options.episodes << " episodes";
    if (!options.shard.whole()) {
      std::cout << "; shard " << options.shard.text() << ": " << options.shard.items(options.episodes).size();
    }
    std::cout << ". The flags, configs, weights and output are fine.\n";
    return 0;
  }
  if (!options.shard.whole()) {
    const auto start = std::chrono::steady_clock::now();
    const auto recordings = record_episodes(setup, options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_collect_part(args.str("out"), options, recordings, seconds, root);
    std::printf("wrote part %s of collect: %zu episode%s to %s in %s; join the parts with set-inspector merge\n",
                options.shard.text().c_str(), recordings.size(), recordings.size() == 1 ? "" : "s",
                args.str("out").c_str(), format_duration(seconds).c_str());
    return 0;
  }
  DatasetWriter writer(args.str("out"), args.on("force"));

  if (!tasks.note.empty()) std::cerr << "note: " << tasks.note << "\n";
  const auto start = std::chrono::steady_clock::now();
  Collection c = collect(setup, options);
  writer.commit(c);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const CollectSummary& s = c.summary;
  std::printf("wrote %s: %d episodes (%s), %lld rows, %s of collection with %d thread%s\n", args.str("out").c_str(),
              s.episodes - s.empty_dropped, options.task.c_str(), static_cast<long long>(s.rows),
              format_duration(seconds).c_str(), options.threads, options.threads == 1 ? "" : "s");
  std::printf(
      "driver %s; falls %d (rows cut after them: %lld, diverged %d, driver estimate not finite %d); pushes %d; reset "
      "triggers %d (false: %d)\n",
      options.driver.c_str(), s.falls, static_cast<long long>(s.rows_cut), s.diverged, s.estimator_faults, s.pushes,
      s.reset_triggers,
      s.false_resets);
  if (s.skill_requests > 0) std::printf("skill requests %d, accepted %d\n", s.skill_requests, s.skills_accepted);
  std::printf(
      "velocity tracking (stride-averaged, 1 s after each command change): vx %.3f  vy %.3f m/s  yaw %.3f rad/s\n",
      s.tracking_rmse[0], s.tracking_rmse[1], s.tracking_rmse[2]);
  if (options.driver != "truth")
    std::printf("driver estimate RMSE (in the loop): h %.4f m  vx %.4f  vy %.4f  vz %.4f m/s\n", s.estimate_rmse[0],
                s.estimate_rmse[1], s.estimate_rmse[2], s.estimate_rmse[3]);
  return 0;
}

// "walk, jump, backflip, sideflip": every single task.
std::string single_tasks() {
  std::vector<std::string> names;
  for (const auto& t : collect_tasks()) names.push_back(t.name);
  return join(names);
}

}  // namespace

cli::Command collect_command() {
  return {"collect",
          "Roll out the policy with truth driving and write a dataset.",
          "Roll the policy out through randomized commands (configs/collect.json), occasional pushes,\n"
          "sensor noise and domain randomization, and write a dataset (obs.npy, priv.npy,\n"
          "episode_start.npy, extras and meta.json; the format: docs/formats.md). Rows after a fall are cut\n"
          "unless --keep-falls.",
          {
              {"task", "NAME", single_tasks() + ", or all (every task the policy has skills for)", "walk"},
              {"episodes", "N", "episodes to roll out", ""},
              cli::seed_flag("dataset seed; episode i gets derive_seed(\"collect-<task>\", S, i)", "1"),
              {"out", "DIR", "dataset directory to create (written to DIR.tmp, renamed on success)", ""},
              {"seconds", "T", "episode length in seconds (shorter when it falls; default: configs/collect.json)", ""},
              cli::threads_flag("worker threads (the dataset is the same for any count)", "2"),
              policy_flag(),
              {"driver", "NAME",
               "estimator driving the policy: truth (the paper's stage-2 data) or any other, "
               "e.g. set:walk, to measure it in the loop",
               "truth"},
              {"start", "STATE",
               "how each episode starts: stand_up (as scenarios and the dashboard do: stand up, then walk) "
               "or locomotion (walking from the first tick); default: configs/collect.json",
               ""},
              {"imu", "",
               "also write the IMU extension the estimators saw (imu.npy, stance_phase.npy): what the Kalman "
               "filter's offline scoring and tune --estimator kf read; without it a dataset is a third of the size",
               ""},
              {"knockdowns", "P",
               "probability per walk segment of a knockdown, a sideways shove with a lift that tips the trot "
               "over (configs/collect.json's knockdowns; default: its probability)",
               ""},
              {"keep-falls", "",
               "keep the rows after a fall, the trunk tilting and falling, up to the reset policy's trigger, where "
               "the episode ends, instead of cutting them at the fall",
               ""},
              {"force", "", "replace DIR if it exists", ""},
              {"shard", "I/N",
               "record only episodes i with i mod N = I (each with its unsharded seed) and write them as a part to "
               "--out DIR; set-inspector merge joins the parts into the unsharded dataset",
               ""},
              {"check", "", "check the flags, configs, weights and output, print the episode count, and stop", ""},
              cli::quiet_flag(),
          },
          run_collect};
}

}  // namespace set::app
