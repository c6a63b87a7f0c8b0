// set-inspector tune: offline black-box tuning of a skill's keyframes (cross-entropy method),
// with truth driving plus noise and randomization; writes configs/skills/NAME.json.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/cli.h"
#include "app/commands.h"
#include "app/condition.h"
#include "common/paths.h"
#include "common/text.h"
#include "engine/lab/tuning/cem.h"
#include "engine/lab/tuning/flip_objective.h"
#include "engine/lab/tuning/flip_trajopt.h"
#include "engine/lab/tuning/kf_objective.h"
#include "engine/lab/tuning/recover_objective.h"
#include "engine/policy/skill_table.h"
#include "engine/robot/episode.h"

namespace set::app {

namespace {

// The skills with keyframes to tune: recover and the flips of the skill table.
std::vector<std::string> tunable_skills() {
  std::vector<std::string> names = {"recover"};
  for (Skill s : all_skills())
    if (is_flip(s)) names.push_back(skill_name(s));
  return names;
}

// A flip's plan, tuned from the shipped file (or, where none exists yet, the file --out names).
int tune_flip(const std::string& name, const TrialSetup& setup, const CemOptions& options, int trials,
              const std::filesystem::path& out) {
  const Skill skill = *skill_from_name(name);
  const std::filesystem::path shipped = default_root() / ("configs/skills/" + name + ".json");
  const std::filesystem::path from = std::filesystem::exists(shipped) ? shipped : out;
  if (!std::filesystem::exists(from))
    throw cli::UsageError("tune --skill " + name + ": needs a start plan at " + shipped.string() + " or --out FILE");
  const FlipConfig start = load_flip_config(from);
  const auto bounds = flip_plan_bounds(start, setup.engine.robot.torque_limit);
  std::vector<double> x0 = flip_plan_vector(start), stddev;
  for (size_t i = 0; i < bounds.size(); ++i) {
    x0[i] = std::clamp(x0[i], bounds[i][0], bounds[i][1]);
    stddev.push_back(0.08 * (bounds[i][1] - bounds[i][0]));
  }
  FlipScore baseline = score_flip(setup, skill, start, trials, options.seed);
  std::printf(
      "tune %s: start plan (%s) succeeds %.0f%%, trunk on the floor in %.0f%% (score %.3f); %d iterations x %d "
      "candidates x %d trials, %.0f N·m\n",
      name.c_str(), from.c_str(), 100 * baseline.success_rate, 100 * baseline.trunk_contact_rate, baseline.score,
      options.iterations, options.population, trials, setup.engine.robot.torque_limit);
  std::fflush(stdout);
  auto plan = [&](const std::vector<double>& x) {
    FlipConfig c = start;
    set_flip_plan_vector(c, x);
    return c;
  };
  auto objective = [&](const std::vector<double>& x, int) {
    return score_flip(setup, skill, plan(x), trials, options.seed).score;
  };
  auto result = cem_maximize(x0, stddev, bounds, objective, options, [](const CemIteration& it) {
    std::printf("  iteration %3d: best %.3f, elite mean %.3f, best so far %.3f\n", it.iteration + 1, it.best,
                it.elite_mean, it.best_so_far);
    std::fflush(stdout);
  });
  const FlipConfig best = plan(result.best);
  const FlipScore final_score = score_flip(setup, skill, best, trials, options.seed);
  if (final_score.score <= baseline.score) {
    std::printf("tune %s: no candidate beat the start plan; %s left unchanged\n", name.c_str(), out.c_str());
    return 0;
  }
  save_flip_config(best, out);
  std::printf("tune %s: best succeeds %.0f%%, trunk on the floor in %.0f%%, mean turn %.0f deg (score %.3f); wrote %s\n",
              name.c_str(), 100 * final_score.success_rate, 100 * final_score.trunk_contact_rate,
              final_score.mean_rotation * 180 / M_PI, final_score.score, out.c_str());
  return 0;
}

// A flip's dense plan by the trajectory optimizer, from a run, started from --from (default: the
// shipped file); written to --out only if it beats the start on the final rollouts.
int tune_flip_trajopt(const std::string& name, const TrialSetup& setup, const cli::Args& args,
                      const CemOptions& options, int rollouts, const std::filesystem::path& out) {
  const Skill skill = *skill_from_name(name);
  FlipTrajoptOptions o;
  o.cem = options;
  o.rollouts = rollouts;
  args.read("final-trials", o.final_rollouts, 1, 100000);
  args.read("knots", o.knots, 2, 64);
  args.read("approach-speed", o.approach_speed, 0.5, 2.0);
  o.resume = args.on("resume");
  o.checkpoint = args.str("checkpoint").empty() ? std::filesystem::path("trajopt-" + name + ".checkpoint.json")
                                                : std::filesystem::path(args.str("checkpoint"));
  const std::filesystem::path from = args.str("from").empty() ? default_root() / ("configs/skills/" + name + ".json")
                                                              : std::filesystem::path(args.str("from"));
  if (!std::filesystem::exists(from))
    throw cli::UsageError("tune --skill " + name + " --method trajopt: no start plan at " + from.string());
  const FlipConfig file_plan = load_flip_config(from);
  const double limit = setup.engine.robot.torque_limit;
  check_flip_torques(file_plan, limit, from.string());
  const FlipConfig start = trajopt_start_plan(file_plan, o);
  std::printf(
      "tune %s --method trajopt: start %s (%d knots, approach cap %.2f m/s), %d iterations x %d candidates x %d "
      "rollouts at %.1f-%.1f m/s, %.0f N·m; checkpoint %s%s\n",
      name.c_str(), from.c_str(), o.knots, o.approach_speed, o.cem.iterations, o.cem.population, o.rollouts,
      o.range.speed[0], o.range.speed[1], limit, o.checkpoint.c_str(), o.resume ? " (resuming)" : "");
  std::fflush(stdout);
  const auto started = std::chrono::steady_clock::now();
  int first_iteration = -1;
  auto result = run_flip_trajopt(setup, skill, start, o, [&](const FlipTrajoptProgress& p) {
    const int done = p.state->iteration;
    if (first_iteration < 0) first_iteration = done - 1;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const double eta = elapsed / (done - first_iteration) * (o.cem.iterations - done);
    const CemIteration& it = p.state->history.back();
    std::printf("  iteration %3d/%d: best %.3f, elite mean %.3f | mean: %s | best: %s | %.0f s, ETA %.0f s\n", done,
                o.cem.iterations, it.best, it.elite_mean, describe(*p.mean).c_str(), describe(*p.best).c_str(), elapsed,
                eta);
    std::fflush(stdout);
  });
  std::printf("tune %s: on %d final rollouts\n  start: %s\n  mean:  %s\n  best candidate: %s\n", name.c_str(),
              o.final_rollouts, describe(result.start_score).c_str(), describe(result.mean_score).c_str(),
              describe(result.best_candidate_score).c_str());
  if (!result.improved) {
    std::printf("tune %s: the search did not beat its start; %s left unchanged\n", name.c_str(), out.c_str());
    return 0;
  }
  save_flip_config(result.best, out);
  std::printf("tune %s: wrote %s\n", name.c_str(), out.c_str());
  return 0;
}

// The Kalman filter's noise and trust settings, on the validation episodes of the datasets.
int tune_kf(const std::string& data, const CemOptions& options, const std::filesystem::path& out) {
  if (data.empty()) throw cli::UsageError("tune --estimator kf needs --data DIR[,DIR...] (truth-driven datasets)");
  std::vector<KfTuningData> sets;
  for (const auto& dir : cli::split_list(data, "--data")) sets.push_back(load_kf_tuning_data(dir));
  const std::filesystem::path shipped = default_root() / "configs/estimators/kf.json";
  const KfConfig start = std::filesystem::exists(out) ? KfConfig::read(out) : KfConfig::read(shipped);
  auto report = [&](const char* what, const KfScore& s) {
    std::printf("tune kf: %s cost %.3f (h / 10 mm + v / 0.1 m/s, summed)\n", what, s.cost);
    for (size_t i = 0; i < sets.size(); ++i)
      std::printf("  %-40s %zu validation episodes: %s\n", sets[i].name.c_str(), sets[i].episodes.size(),
                  format_rmse(s.per_dataset[i]).c_str());
    std::fflush(stdout);
  };
  const KfScore baseline = score_kf(start, sets);
  report("start", baseline);
  const auto bounds = kf_bounds();
  std::vector<double> x0 = kf_vector(start), stddev;
  for (size_t i = 0; i < bounds.size(); ++i) {
    x0[i] = std::clamp(x0[i], bounds[i][0], bounds[i][1]);
    stddev.push_back(0.15 * (bounds[i][1] - bounds[i][0]));
  }
  auto objective = [&](const std::vector<double>& x, int) { return -score_kf(kf_from_vector(start, x), sets).cost; };
  auto result = cem_maximize(x0, stddev, bounds, objective, options, [](const CemIteration& it) {
    std::printf("  iteration %3d: best cost %.3f, elite mean %.3f, best so far %.3f\n", it.iteration + 1, -it.best,
                -it.elite_mean, -it.best_so_far);
    std::fflush(stdout);
  });
  const KfConfig best = kf_from_vector(start, result.best);
  const KfScore tuned = score_kf(best, sets);
  if (tuned.cost >= baseline.cost) {
    std::printf("tune kf: no candidate beat the start; %s left unchanged\n", out.c_str());
    return 0;
  }
  report("tuned", tuned);
  save_kf_config(best, out,
                 "Linear KF baseline (MIT Cheetah-Software LinearKFPositionVelocityEstimator), tuned by `set-inspector "
                 "tune --estimator kf --data " +
                     data + " --iterations " + std::to_string(options.iterations) + " --population " +
                     std::to_string(options.population) + " --seed " + std::to_string(options.seed) +
                     "` on the validation episodes (cost " + std::to_string(baseline.cost) + " -> " +
                     std::to_string(tuned.cost) + ").");
  std::printf("tune kf: wrote %s\n", out.c_str());
  return 0;
}

}  // namespace

namespace {

int run_tune(const cli::Args& args) {
  CemOptions options;
  args.read("iterations", options.iterations, 1, 1000);
  args.read("population", options.population, 2, 1000);
  args.read("elites", options.elites, 1, options.population);  // at most the population it is chosen from
  args.read("threads", options.threads, 1, 64);
  args.read("seed", options.seed, 0, 1LL << 62);
  const std::string estimator = args.str("estimator");
  if (!estimator.empty()) {
    if (estimator != "kf")
      throw cli::UsageError("--estimator '" + estimator +
                            "': only kf is tuned here (set and mlp are trained: set-inspector train)");
    args.refuse_given({"condition", "falls-only"}, "with --estimator kf (it tunes on datasets)");
    return tune_kf(args.str("data"), options,
                   args.str("out").empty() ? default_root() / "configs/estimators/kf.json"
                                           : std::filesystem::path(args.str("out")));
  }
  std::string skill = args.str("skill");
  if (skill == "jump") {
    std::cerr << "set-inspector tune: the running jump is not keyframed: it plans its push from the estimated height\n"
                 "  (configs/skills/jump.json holds its gains)\n";
    return 2;
  }
  const std::vector<std::string> tunable = tunable_skills();
  if (std::find(tunable.begin(), tunable.end(), skill) == tunable.end())
    throw cli::UsageError("unknown --skill '" + skill + "' (" + join(tunable) + ")");
  const int trials = static_cast<int>(args.integer("trials", 1, 1000));
  const bool falls_only = args.on("falls-only");
  std::filesystem::path out = args.str("out").empty() ? default_root() / ("configs/skills/" + skill + ".json")
                                                      : std::filesystem::path(args.str("out"));
  TrialSetup setup = load_trial_setup(default_root());
  const std::string condition = apply_condition(args, default_root(), setup.engine);
  std::printf("tune %s: %s condition\n", skill.c_str(), condition.c_str());
  const std::string method = args.str("method");
  if (method != "keyframes" && method != "trajopt")
    throw cli::UsageError("unknown --method '" + method + "' (keyframes | trajopt)");
  if (method == "trajopt") {
    if (skill == "recover")
      throw cli::UsageError("--method trajopt optimizes a flip (" + join(tunable) + " but recover)");
    return tune_flip_trajopt(skill, setup, args, options, trials, out);
  }
  args.refuse_given({"knots", "final-trials", "checkpoint", "resume", "approach-speed", "from"},
                    "without --method trajopt");
  if (skill != "recover") return tune_flip(skill, setup, options, trials, out);

  RecoverConfig start = setup.policy.recover;
  auto bounds = RecoverConfig::bounds();
  std::vector<double> stddev;
  for (const auto& b : bounds) stddev.push_back(0.25 * (b[1] - b[0]));
  RecoverScore baseline = score_recover(setup, start, trials, options.seed, 8.0, falls_only);
  std::printf("tune recover: start config succeeds %.0f%% (score %.3f); %d iterations x %d candidates x %d trials\n",
              100 * baseline.success_rate, baseline.score, options.iterations, options.population, trials);
  auto objective = [&](const std::vector<double>& x, int) {
    RecoverConfig c = start;
    c.from_vector(x);
    return score_recover(setup, c, trials, options.seed, 8.0, falls_only).score;
  };
  auto result = cem_maximize(start.to_vector(), stddev, bounds, objective, options, [](const CemIteration& it) {
    std::printf("  iteration %3d: best %.3f, elite mean %.3f, best so far %.3f\n", it.iteration + 1, it.best,
                it.elite_mean, it.best_so_far);
    std::fflush(stdout);
  });
  RecoverConfig best = start;
  best.from_vector(result.best);
  RecoverScore final_score = score_recover(setup, best, trials, options.seed, 8.0, falls_only);
  if (final_score.score <= baseline.score) {
    std::printf("tune recover: no candidate beat the start config; %s left unchanged\n", out.c_str());
    return 0;
  }
  save_recover_config(best, out);
  std::printf("tune recover: best succeeds %.0f%% in %.2f s on average (score %.3f); wrote %s\n",
              100 * final_score.success_rate, final_score.mean_time, final_score.score, out.c_str());
  return 0;
}

}  // namespace

cli::Command tune_command() {
  return {
      "tune",
      "Tune a skill's keyframes offline (cross-entropy method).",
      "Tune a skill's keyframes offline with the cross-entropy method, truth driving\n"
      "with sensor noise and randomization on; or, with --estimator kf, the Kalman\n"
      "filter's noise settings on the validation episodes of datasets. Deterministic for a seed.\n"
      "--method trajopt optimizes a flip's dense plan from a run (1.0-1.5 m/s, gently turning\n"
      "run-up): joint targets, feed-forward torques and PD shares per knot for each leg group,\n"
      "each candidate on the same randomized rollouts per iteration, a rollout failed where a body\n"
      "but the feet touches the floor from take-off until back in Locomotion (the trunk: at any\n"
      "time); a checkpoint after every iteration, --resume continues it to the same bits. Example:\n"
      "  set-inspector tune --skill sideflip --method trajopt --iterations 40 --population 24\n"
      "      --elites 5 --trials 6 --threads 1 --seed 11 --out plan.json",
      {
          {"skill", "NAME", join(tunable_skills(), " | "), "recover"},
          {"iterations", "N", "CEM iterations", "12"},
          {"population", "N", "candidates per iteration", "24"},
          {"elites", "N", "candidates kept to refit the search distribution", "6"},
          {"trials", "N",
           "episodes per candidate (recover: side, back and a pushed fall in turn; flips: running trials)", "9"},
          cli::seed_flag("tuning seed: candidates and episodes derive from it", "1"),
          cli::threads_flag("worker threads", "2"),
          {"falls-only", "", "score candidates on pushed falls only", ""},
          condition_flag("the skills' trials: "),
          {"estimator", "NAME",
           "kf: tune the Kalman filter's noise on the validation episodes of --data instead of a skill", ""},
          {"data", "DIR[,DIR...]", "truth-driven datasets for --estimator kf", ""},
          {"method", "NAME",
           "keyframes: CEM over the skill's keyframes; trajopt: the flip trajectory optimizer (--trials: rollouts per "
           "candidate)",
           "keyframes"},
          {"knots", "N", "trajopt: knots of the dense push", "10"},
          {"final-trials", "N", "trajopt: rollouts on which the start, the final mean and the best are judged", "40"},
          {"approach-speed", "M/S", "trajopt: the plan's approach cap (the trot slows to at most this)", "1.5"},
          {"from", "FILE", "trajopt: the start plan (default: configs/skills/NAME.json)", ""},
          {"checkpoint", "FILE",
           "trajopt: the checkpoint written every iteration (default trajopt-NAME.checkpoint.json)", ""},
          {"resume", "", "trajopt: continue the run in --checkpoint", ""},
          {"out", "FILE",
           "where to write the tuned config (default: configs/skills/NAME.json; kf: configs/estimators/kf.json)", ""},
      },
      run_tune};
}

}  // namespace set::app
