#include "engine/lab/evaluation/paper_report.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <numbers>
#include <sstream>

#include "common/text.h"
#include "engine/robot/estimator_factory.h"
#include "estimator/registry/registry.h"

namespace set {

namespace {

std::string fmt(const char* format, double v) {
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

std::string row(const std::vector<std::string>& cells) {
  std::string out = "|";
  for (const auto& c : cells) out += " " + c + " |";
  return out + "\n";
}

std::string header(const std::vector<std::string>& cells) {
  std::string out = row(cells) + "|";
  for (size_t i = 0; i < cells.size(); ++i) out += " --- |";
  return out + "\n";
}

const RunResult* find_run(const PaperSuiteResult& r, const std::string& task, const std::string& condition,
                          const std::string& driver) {
  for (const auto& run : r.runs)
    if (run.task == task && run.condition == condition && run.estimator == driver) return &run;
  return nullptr;
}

std::string unavailable_reason(const PaperPlan& plan, const std::string& task, const std::string& condition,
                               const std::string& driver) {
  for (const auto& p : plan.runs)
    if (p.spec.task == task && p.spec.condition == condition && p.spec.driver == driver) return p.unavailable;
  return "not planned";
}

std::string resolved(const PaperPlan& plan, const std::string& kind) {
  auto it = plan.resolved.find(kind);
  return it == plan.resolved.end() ? kind : it->second;
}

std::vector<std::string> targets_of(const std::array<double, 4>& r) {
  return {format_h(r[0]), format_v(r[1]), format_v(r[2]), format_v(r[3])};
}

double degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

// The one line that differs between a run in one go and the same run sharded and merged.
std::string wall_time_line(const PaperSuiteResult& result) {
  if (result.shards.empty())
    return "Wall time: " + fmt("%.0f", result.seconds) + " s with " + std::to_string(result.threads) + " thread" +
           (result.threads == 1 ? "" : "s") + ".";
  double longest = 0;
  for (const auto& shard : result.shards) longest = std::max(longest, shard.value("wall_seconds", 0.0));
  return "Wall time: " + std::to_string(result.shards.size()) + " shards merged by `set-inspector merge`, " +
         fmt("%.0f", result.seconds) + " s in all, the longest " + fmt("%.0f", longest) + " s.";
}

// A walking run's cells after its names: trials, falls, tracking vx / vy / yaw, and the paired
// verdict of its per-trial tracking (own) against the truth-driven run's (reference): "—" for the
// truth-driven run itself or when the two do not pair.
std::vector<std::string> tracking_cells(std::vector<std::string> names, const RunResult& run,
                                        const std::vector<SquaredErrors>& own,
                                        const std::vector<SquaredErrors>& reference, bool is_reference) {
  const std::string paired =
      is_reference || own.size() != reference.size() || reference.empty()
          ? "—"
          : verdicts_text(paired_rmse_difference(own, reference, run_bootstrap(run.seed)), {"vx", "vy", "yaw"});
  for (const std::string& cell : {std::to_string(run.trials), std::to_string(run.falls), format_v(run.tracking_rmse[0]),
                                  format_v(run.tracking_rmse[1]), format_v(run.tracking_rmse[2]), paired})
    names.push_back(cell);
  return names;
}

// Table I with the learned policies: tracking per row, paired against Ground-true; the estimators'
// errors in shadow of the ground_true policy's truth-driven run; the paper's ordering checked pair
// by pair; Fig. 3's analogue.
void learned_table(std::ostream& out, const PaperSuiteResult& result, const PaperPlan& plan,
                   const std::vector<std::string>& figures) {
  out << "\n## Table I with learned policies (PPO; `configs/scenarios/walk.json`)\n\n";
  out << "The paper's rows with its learned policies ([learned policy](../../learned-policy.md)): Ground-true, SET "
         "and MLP are the `ground_true` policy (`rl-walk`, reading o and o') fed by the truth or by an estimator "
         "trained on its own rollouts; Implicit (`rl-walk-implicit`, the last 20 o) and w/o Estimator "
         "(`rl-walk-blind`, o only) are policies trained without o'. Same trials (episodes, commands, pushes) in "
         "every row; tracking as in Table I above; paired against Ground-true by the bootstrap over whole "
         "trials.\n\n";
  out << header({"row", "policy", "driver", "trials", "falls", "tracking vx", "tracking vy", "tracking yaw",
                 "vs Ground-true (paired)"});
  const std::string truth_task = learned_walk_task(learned_rows().front().policy);
  const auto truth_tracking = tracking_per_trial(result.logs, truth_task, "nominal", "truth");
  std::map<std::string, std::vector<SquaredErrors>> tracking;  // by row label
  uint64_t seed = 1;
  for (const auto& r : learned_rows()) {
    const std::string task = learned_walk_task(r.policy), driver = resolved(plan, r.driver);
    const RunResult* run = find_run(result, task, "nominal", driver);
    if (!run) {
      out << row({r.label, r.policy, driver, "—", "—", unavailable_reason(plan, task, "nominal", driver), "", "", ""});
      continue;
    }
    seed = run->seed;
    tracking[r.label] = tracking_per_trial(result.logs, task, "nominal", driver);
    out << row(
        tracking_cells({r.label, r.policy, driver}, *run, tracking[r.label], truth_tracking, r.driver == "truth"));
  }

  // The paper: Ground-true ≈ SET < MLP ≪ Implicit, w/o Estimator (its tracking errors).
  struct Claim {
    std::string a, b, text;
    Verdict expected;
  };
  const std::vector<Claim> claims = {{"SET (ours)", "Ground-true", "Ground-true ≈ SET", Verdict::NoDifference},
                                     {"SET (ours)", "MLP", "SET < MLP", Verdict::Better},
                                     {"MLP", "Implicit", "MLP ≪ Implicit", Verdict::Better},
                                     {"MLP", "w/o Estimator", "MLP ≪ w/o Estimator", Verdict::Better}};
  out << "\nThe paper's ordering (Ground-true ≈ SET < MLP ≪ Implicit, w/o Estimator), each step by the paired 95 % "
         "interval of the tracking-RMSE difference (first minus second):\n\n";
  for (const auto& c : claims) {
    if (!tracking.count(c.a) || !tracking.count(c.b) || tracking[c.a].size() != tracking[c.b].size()) {
      out << "- " << c.text << ": not measured (a row did not run)\n";
      continue;
    }
    const BootstrapOptions bootstrap = run_bootstrap(seed);
    const PairedDifference d = paired_rmse_difference(tracking[c.a], tracking[c.b], bootstrap);
    const bool can_tell = static_cast<int>(tracking[c.a].size()) >= bootstrap.min_trials_for_verdict;
    std::vector<std::string> parts;
    const char* names[] = {"vx", "vy"};
    for (int k = 0; k < 2; ++k)
      parts.push_back(std::string(names[k]) + " " + fmt("%+.3f", d.difference[k]) + " [" +
                      fmt("%+.3f", d.interval[k].lo) + ", " + fmt("%+.3f", d.interval[k].hi) + "]: " +
                      (!can_tell                    ? "too few trials to tell"
                       : d.verdict[k] == c.expected ? "confirmed"
                                                    : "refuted"));
    out << "- " << c.text << " (" << c.a << " − " << c.b << "): " << join(parts, "; ") << "\n";
  }

  // The estimators in shadow of the truth-driven run, and in their own loop.
  const RunResult* truth_run = find_run(result, truth_task, "nominal", "truth");
  out << "\nEstimation error on the ground_true policy's trajectories: shadow = on the truth-driven run (the same "
         "data for every estimator), in-loop = the estimator's own driving run.\n\n";
  out << header({"estimator", "shadow h", "shadow vx", "shadow vy", "shadow vz", "in-loop vx", "in-loop vy"});
  std::vector<std::string> estimators = learned_row_estimators();
  estimators.push_back("kf");
  for (const std::string& kind : estimators) {
    const std::string name = resolved(plan, kind);
    if (!truth_run || !truth_run->shadow_rmse.count(name)) {
      out << row({name, plan.why_missing(kind).empty() ? "not run" : plan.why_missing(kind)});
      continue;
    }
    const auto t = targets_of(truth_run->shadow_rmse.at(name));
    const RunResult* own = find_run(result, truth_task, "nominal", name);
    out << row({name, t[0], t[1], t[2], t[3], own ? format_v(own->rmse[1]) : "—", own ? format_v(own->rmse[2]) : "—"});
  }
  if (std::find(figures.begin(), figures.end(), "fig3-training-curves.png") != figures.end())
    out << "\nFig. 3's analogue, the training curves of the three trained policies (return and tracking RMSE "
           "against environment steps, from each shipped run's `curve.csv`): `fig3-training-curves.png`.\n";
}

// What every section of the report reads.
struct ReportInputs {
  const PaperSuiteResult& result;
  const PaperConfig& paper;
  const TrialRules& rules;
  const PaperPlan& plan;
  const CrossTransfer& cross;
  const std::vector<std::string>& figures;
};

// The title, N, the wall time, the estimators behind the names and the plan's notes.
void write_preamble(std::ostream& out, const ReportInputs& in) {
  const int n = in.result.trials;
  out << "# Evaluation report (`set-inspector eval --suite paper`)\n\n";
  out << "N = " << n << " trials per cell (the paper: 2048), seed "
      << (in.result.runs.empty() ? 0 : in.result.runs[0].seed) << ", " << in.result.logs.size()
      << " trials in all. Every number below is computed from `trials.jsonl` (one record per trial); `results.json` "
         "holds the same runs. RMSE: h in m, velocities in m/s; ticks after a fall are left out and the fall "
         "counted.\n\n";
  out << wall_time_line(in.result) << "\n\n";
  out << "Estimators: SET = `" << resolved(in.plan, "set") << "`, MLP = `" << resolved(in.plan, "mlp")
      << "`, set-tf = `" << resolved(in.plan, "set-tf")
      << "`, KF = `kf` (`configs/estimators/kf.json`, its noise tuned on validation data by `set-inspector tune "
         "--estimator kf`)";
  for (const auto& d : in.plan.drivers) {  // kinds registered beside the built-in ones, extra estimators
    const EstimatorKind* kind = find_estimator_kind(d.kind);
    if (!kind || kind->registered) out << ", " << d.label << " = `" << resolved(in.plan, d.kind) << "`";
  }
  out << ".\n\n";
  if (!in.plan.notes.empty()) {
    out << "Notes:\n\n";
    for (const auto& note : in.plan.notes) out << "- " << note << "\n";
    out << "\n";
  }
}

// Table I: each paper row driving the walk, its tracking error paired against Ground-true.
void write_walking_tracking(std::ostream& out, const ReportInputs& in) {
  out << "## Table I: walking (`configs/scenarios/walk.json`, configured noise and randomization)\n\n";
  out << "Tracking error: RMSE of the stride-averaged true body velocity against the command (m/s; yaw rate "
         "rad/s), in Locomotion from 1 s after each command change, with each driver in the loop.\n\n";
  out << "Against Ground-true: each driver's tracking error minus the truth-driven run's, paired over the same "
         "trials (the same episodes and commands), by the 95 % interval of a bootstrap over whole trials: better "
         "(lower), worse or no difference.\n\n";
  out << header({"driver", "estimator", "trials", "falls", "tracking vx", "tracking vy", "tracking yaw",
                 "vs Ground-true (paired)"});
  const auto truth_tracking = tracking_per_trial(in.result.logs, "walk", "nominal", "truth");
  for (const auto& d : in.plan.drivers) {
    const std::string name = resolved(in.plan, d.kind);
    if (const RunResult* run = find_run(in.result, "walk", "nominal", name)) {
      out << row(tracking_cells({d.label, name}, *run, tracking_per_trial(in.result.logs, "walk", "nominal", name),
                                truth_tracking, name == "truth"));
    } else
      out << row({d.label, name, "—", "—", unavailable_reason(in.plan, "walk", "nominal", name), "", "", ""});
  }
  out << row({"Implicit", "—", "—", "—", "a learned policy's row: the table below", "", "", ""});
}

// Table I, estimation: each estimator's shadow and in-loop error, SET paired against each other one.
void write_walking_estimation(std::ostream& out, const ReportInputs& in) {
  out << "\nEstimation error: shadow = on the truth-driven trajectories (every estimator sees the same data); "
         "in-loop = the estimator's own driving run.\n\n";
  out << "SET against each other estimator: the paired difference of their shadow RMSE over the same trials.\n\n";
  out << header({"estimator", "model", "shadow h", "shadow vx", "shadow vy", "shadow vz", "in-loop vx", "in-loop vy",
                 "SET against it (shadow, paired)"});
  const RunResult* walk_truth = find_run(in.result, "walk", "nominal", "truth");
  const std::string set_name = resolved(in.plan, "set");
  for (const auto& d : in.plan.drivers) {
    if (d.kind == "truth" || d.kind == "none") continue;
    const std::string name = resolved(in.plan, d.kind);
    const RunResult* own = find_run(in.result, "walk", "nominal", name);
    if (walk_truth && walk_truth->shadow_rmse.count(name) && own) {
      auto t = targets_of(walk_truth->shadow_rmse.at(name));
      const std::string paired = d.kind == "set" || !walk_truth->shadow_per_trial.count(set_name)
                                     ? "—"
                                     : verdicts_text(paired_rmse_difference(walk_truth->shadow_per_trial.at(set_name),
                                                                            walk_truth->shadow_per_trial.at(name),
                                                                            run_bootstrap(walk_truth->seed)),
                                                     {"h", "vx", "vy", "vz"});
      out << row({d.label, name, t[0], t[1], t[2], t[3], format_v(own->rmse[1]), format_v(own->rmse[2]), paired});
    } else {
      out << row({d.label, name, in.plan.why_missing(d.kind).empty() ? "not run" : in.plan.why_missing(d.kind)});
    }
  }
}

// Table I's ablation rows (SET-1e4, SET-H1): shadow only, on the truth-driven walk.
void write_walking_ablations(std::ostream& out, const ReportInputs& in) {
  const RunResult* walk_truth = find_run(in.result, "walk", "nominal", "truth");
  const std::vector<std::array<std::string, 3>> ablation_rows = {
      {"SET-1e4", "set:walk-1e4",
       "no weights: train `set` on a tenth of the walk data into assets/weights/set-walk-1e4.safetensors"},
      {"SET-H1", "set:walk-h1",
       "no weights: train `set` with context H = 1 into assets/weights/set-walk-h1.safetensors"}};
  for (const auto& [label, name, why] : ablation_rows) {
    if (walk_truth && walk_truth->shadow_rmse.count(name)) {
      auto t = targets_of(walk_truth->shadow_rmse.at(name));
      out << row({label, name, t[0], t[1], t[2], t[3], "shadow only", "", ""});
    } else {
      out << row({label, "—", why});
    }
  }
}

// Table II: every shadow estimator on the truth-driven jump tasks, whole episode and skill window.
void write_shadow_table(std::ostream& out, const ReportInputs& in) {
  out << "\n## Table II: shadow RMSE on the jump tasks (truth driving, `configs/scenarios/<task>.json`)\n\n";
  out << "Whole episode and skill window (request to touchdown + 0.5 s); teacher-forced = true o' fed back as "
         "context (only SETs feed back, so MLP and KF have no teacher-forced row).\n\n";
  out << header({"task", "estimator", "mode", "trials", "ticks", "h", "vx", "vy", "vz", "window ticks", "window h",
                 "window vx", "window vy", "window vz"});
  std::vector<std::string> table2;  // every kind scored in shadow, as it resolved
  for (const auto& kind : in.plan.shadow) table2.push_back(resolved(in.plan, kind));
  for (const auto& task : jump_tasks()) {
    const RunResult* run = find_run(in.result, task, "nominal", "truth");
    if (!run) {
      out << row({task, "—", "—", "—", unavailable_reason(in.plan, task, "nominal", "truth")});
      continue;
    }
    for (const auto& name : table2)
      for (const std::string suffix : {"", "/tf"}) {
        const std::string key = name + suffix;
        if (!run->shadow_rmse.count(key)) {
          if (suffix.empty()) out << row({task, name, "shadow", "—", "no weights"});
          continue;
        }
        auto w = targets_of(run->shadow_rmse.at(key));
        auto s = targets_of(run->window_rmse.at(key));
        out << row({task, name, suffix.empty() ? "shadow" : "teacher-forced", std::to_string(run->trials),
                    std::to_string(run->shadow_ticks.at(key)), w[0], w[1], w[2], w[3],
                    std::to_string(run->window_ticks.at(key)), s[0], s[1], s[2], s[3]});
      }
  }
}

// Table II, paired: SET against each other paper estimator per task, and the counts over all.
void write_shadow_comparison(std::ostream& out, const ReportInputs& in) {
  const std::string set_name = resolved(in.plan, "set");
  std::vector<std::string> others, labels;  // the other paper rows that estimate (not none, not truth)
  for (const auto& d : in.plan.drivers)
    if (d.kind != "set" && !is_builtin_estimator(d.kind))
      others.push_back(resolved(in.plan, d.kind)), labels.push_back(d.label);
  out << "\nSET (`" << set_name << "`) against " << join_list(labels, "and")
      << ", shadow over whole episodes, paired over the same trials (95 % bootstrap interval "
         "of the RMSE difference):\n\n";
  std::vector<VerdictCounts> table2_counts(others.size());
  for (const auto& task : jump_tasks()) {
    const RunResult* run = find_run(in.result, task, "nominal", "truth");
    if (!run || !run->shadow_per_trial.count(set_name)) continue;
    std::vector<std::string> against;
    for (size_t o = 0; o < others.size(); ++o) {
      if (!run->shadow_per_trial.count(others[o])) continue;
      const PairedDifference d = paired_rmse_difference(run->shadow_per_trial.at(set_name),
                                                        run->shadow_per_trial.at(others[o]), run_bootstrap(run->seed));
      for (Verdict v : d.verdict) table2_counts[o].add(v);
      against.push_back("against " + others[o] + ": " + verdicts_text(d, {"h", "vx", "vy", "vz"}));
    }
    out << "- " << task << ": " << join(against, "; ") << "\n";
  }
  std::vector<std::string> totals;
  for (size_t o = 0; o < others.size(); ++o)
    if (table2_counts[o].compared > 0)
      totals.push_back("against " + others[o] + " " + verdict_counts_text(table2_counts[o]));
  if (!totals.empty()) out << "\nSET over Table II's tasks and targets: " << join(totals, "; ") << ".\n";
}

// Fig. 4: SET and the MLP trained on each task applied to each task, paired per target.
void write_cross_transfer(std::ostream& out, const ReportInputs& in) {
  out << "\n## Fig. 4: cross-transfer (shadow RMSE, truth driving)\n\n";
  out << "Estimators trained on a task (rows) applied to a task (columns). The paper's grid is trained on jump, "
         "backflip, sideflip and all × applied to the three jump tasks × 4 targets = 48 cells; walk is an extra "
         "row.\n\n";
  out << "SET against MLP per target: the 95 % interval of their paired RMSE difference over the same trials "
         "(bootstrap over whole trials) says better, worse or no difference (with fewer than "
      << BootstrapOptions{}.min_trials_for_verdict << " trials it cannot tell: no difference).\n\n";
  out << header({"trained on", "applied to", "SET h", "SET vx", "SET vy", "SET vz", "MLP h", "MLP vx", "MLP vy",
                 "MLP vz", "SET vs MLP"});
  for (size_t r = 0; r < in.cross.trained_on.size(); ++r)
    for (size_t a = 0; a < in.cross.applied_to.size(); ++a) {
      const CrossCell& cl = in.cross.cells[r][a];
      if (!cl.set_ok || !cl.mlp_ok) {
        std::string why =
            cl.why == "no weights" ? "no weights (train `set` and `mlp` with `set-inspector train --data <" +
                                         in.cross.trained_on[r] + " dataset>`)"
            : cl.why == "skill not built" ? "not available: the policy has no " + in.cross.applied_to[a] + " skill yet"
                                          : cl.why;
        out << row({in.cross.trained_on[r], in.cross.applied_to[a], why});
        continue;
      }
      auto s = targets_of(cl.set), m = targets_of(cl.mlp);
      VerdictCounts cell;
      for (Verdict v : cl.set_vs_mlp) cell.add(v);
      out << row({in.cross.trained_on[r], in.cross.applied_to[a], s[0], s[1], s[2], s[3], m[0], m[1], m[2], m[3],
                  verdict_counts_text(cell)});
    }
  out << "\nSET against MLP over the paper's 48 cells: " << verdict_counts_text(in.cross.paper) << " ("
      << 48 - in.cross.paper.compared
      << " not compared: no weights, no skill or left out by --tables; the paper: SET lower in 32 of 48, on point "
         "values). Walk row: "
      << verdict_counts_text(in.cross.walk) << "."
      << (std::find(in.figures.begin(), in.figures.end(), "fig4-cross-transfer.png") != in.figures.end()
              ? " Heatmap: `fig4-cross-transfer.png`."
              : "")
      << "\n";
}

// Table III: success rates under stress per task and driver; the pairs whose rates differ go to `separations`.
void write_success_rates(std::ostream& out, const ReportInputs& in, std::vector<std::string>& separations) {
  char stress[300];
  std::snprintf(stress, sizeof stress,
                "sensor noise × %.2f, friction [%.2f, %.2f], payload [%.2f, %.2f] kg, motor strength [%.2f, %.2f], PD "
                "gains × [%.2f, %.2f] (`configs/evaluation/paper.json` \"stress\")",
                in.paper.noise_scale, in.paper.friction[0], in.paper.friction[1], in.paper.payload_mass[0],
                in.paper.payload_mass[1], in.paper.motor_strength[0], in.paper.motor_strength[1],
                in.paper.pd_gain_scale[0], in.paper.pd_gain_scale[1]);
  out << "\n## Table III analogue: success rates under stronger noise and randomization\n\n";
  out << "The stand-in for the real world: " << stress
      << ". A skill succeeds when it lands and is back in Locomotion with no fall "
      << fmt("%g", in.rules.skill_success.verdict_after_landing) << " s later, heading within "
      << fmt("%.0f", degrees(in.rules.skill_success.heading_tolerance)) << "° (flips: 360° ± "
      << fmt("%.0f", degrees(in.rules.skill_success.turn_tolerance)) << "° turned). Wilson 95 % intervals.\n\n";
  out << header({"task", "driver", "estimator", "trials", "successes", "rate", "Wilson 95 %", "falls"});
  std::vector<std::string> tasks = jump_tasks();
  for (const auto& task : jump_tasks()) tasks.push_back("distillation-" + task);
  for (const auto& task : tasks) {
    std::vector<std::pair<std::string, const RunResult*>> measured;
    std::vector<DriverRow> drivers = in.plan.drivers;
    if (task.rfind("distillation-", 0) == 0) drivers = {{"SET (all)", "set:all"}, {"MLP (all)", "mlp:all"}};
    for (const auto& d : drivers) {
      const std::string name = resolved(in.plan, d.kind);
      const RunResult* run = find_run(in.result, task, "stress", name);
      if (!run) {
        out << row({task, d.label, name, "—", unavailable_reason(in.plan, task, "stress", name)});
        continue;
      }
      measured.push_back({d.label, run});
      out << row({task, d.label, name, std::to_string(run->trials),
                  std::to_string(run->successes) + " / " + std::to_string(run->attempts),
                  fmt("%.2f", run->success_rate),
                  "[" + fmt("%.2f", run->success_ci[0]) + ", " + fmt("%.2f", run->success_ci[1]) + "]",
                  std::to_string(run->falls)});
    }
    for (size_t i = 0; i < measured.size(); ++i)
      for (size_t j = 0; j < measured.size(); ++j) {
        const RunResult &a = *measured[i].second, &b = *measured[j].second;
        const Interval d = newcombe_difference(a.successes, a.attempts, b.successes, b.attempts);
        if (d.lo > 0)
          separations.push_back(task + ": " + measured[i].first + " above " + measured[j].first + " by " +
                                fmt("%.2f", a.success_rate - b.success_rate) + " [" + fmt("%.2f", d.lo) + ", " +
                                fmt("%.2f", d.hi) + "]");
      }
  }
}

// Table III, reset: falls, stand-ups and the reset policy's missed and false triggers per driver.
void write_reset(std::ostream& out, const ReportInputs& in) {
  out << "\nReset (`configs/scenarios/reset.json`: running, then a shove that knocks the robot over): missed "
         "triggers = falls without a reset-policy trigger within "
      << fmt("%g", in.rules.scenario.reset_within)
      << " s; false triggers = triggers with the true trunk CoM above h*_walk; stand-ups = back in Locomotion, "
         "upright, within "
      << fmt("%g", in.rules.fall.stand_within) << " s of the fall.\n\n";
  out << header(
      {"driver", "estimator", "trials", "falls", "stand-ups", "reset success", "missed triggers", "false triggers"});
  for (const auto& d : in.plan.drivers) {
    const std::string name = resolved(in.plan, d.kind);
    const RunResult* run = find_run(in.result, "reset", "stress", name);
    if (!run) {
      out << row({d.label, name, "—", unavailable_reason(in.plan, "reset", "stress", name)});
      continue;
    }
    out << row({d.label, name, std::to_string(run->trials), std::to_string(run->falls), std::to_string(run->stand_ups),
                run->reset_success_rate ? fmt("%.2f", *run->reset_success_rate) : "no falls",
                std::to_string(run->missed_resets), std::to_string(run->false_resets)});
  }
}

// The differences in success rate that Table III's intervals claim.
void write_separations(std::ostream& out, const std::vector<std::string>& separations) {
  out << "\nDifferences claimed (the 95 % Newcombe interval of the difference in success rate excludes 0): "
      << (separations.empty() ? std::string("none at this N.") : "") << "\n";
  for (const auto& s : separations) out << "- " << s << "\n";
}

// The leak check: SET with and without the cmd inputs on the running jump.
void write_leak_check(std::ostream& out, const ReportInputs& in) {
  out << "\n## Leak check: the jump bit of o\n\n";
  out << "The jump bit (cmd[4] of o) clears when ĥ reaches the target, so it carries information about h. The check "
         "compares SET's skill-window h error with a SET trained without the cmd inputs.\n\n";
  out << "Both are trained on the same jump data with the same recipe (`set:jump` and `set:jump-nocmd`, the latter "
         "with `drop_command_inputs`: o's 5 cmd inputs are 0 for the model); shadow RMSE on the truth-driven "
         "running-jump "
         "run, the task they were trained for.\n\n";
  out << header({"task", "SET", "window h (full inputs)", "SET without cmd", "window h (without cmd inputs)",
                 "whole h (full)", "whole h (without cmd)"});
  const RunResult* jump_truth = find_run(in.result, "jump", "nominal", "truth");
  const std::string full = "set:jump", blind = "set:jump-nocmd";
  if (!jump_truth) {
    out << row({"jump", full, unavailable_reason(in.plan, "jump", "nominal", "truth"), "—"});
  } else {
    const auto& window = jump_truth->window_rmse;
    auto window_h = [&](const std::string& name, const std::string& missing) {
      return window.count(name) ? format_h(window.at(name)[0]) : missing;
    };
    std::vector<std::string> cells = {
        "jump", full, window_h(full, "no weights"), blind,
        window_h(blind, "no weights (train with a config holding \"drop_command_inputs\": true)")};
    if (window.count(full) && window.count(blind))
      for (const auto& name : {full, blind}) cells.push_back(format_h(jump_truth->shadow_rmse.at(name)[0]));
    out << row(cells);
  }
}

// The runs with trials that failed without a fall, or with non-finite estimates.
void write_failures(std::ostream& out, const ReportInputs& in) {
  out << "\n## Trials that failed without a fall\n\n";
  int failed_runs = 0;
  for (const auto& run : in.result.runs) {
    std::vector<std::string> faults;
    for (const auto& [name, count] : run.estimator_faults)
      if (count > 0) faults.push_back(name + " in " + std::to_string(count));
    if (run.failures == 0 && faults.empty()) continue;
    ++failed_runs;
    out << "- " << run.task << " (" << run.condition << ") driven by " << run.estimator << ": " << run.failures
        << " failed (" << run.diverged << " diverged)"
        << (faults.empty() ? "" : "; non-finite estimates: " + join(faults)) << "\n";
  }
  if (failed_runs == 0)
    out << "None: no simulation diverged, no estimate went non-finite, no trial ended off the ground.\n";
}

// What was not run, and why.
void write_unavailable(std::ostream& out, const ReportInputs& in) {
  out << "\n## Not available, and why\n\n";
  for (const auto& p : in.plan.runs)
    if (!p.unavailable.empty())
      out << "- " << p.spec.task << " (" << p.spec.condition << ") driven by " << p.spec.driver << ": " << p.unavailable
          << "\n";
  for (const auto& variant : ablation_variants())
    if (std::find(in.plan.ablations.begin(), in.plan.ablations.end(), "set:" + variant) == in.plan.ablations.end())
      out << "- set:" << variant << ": no weights.\n";
}

// The figures, inline.
void write_figures(std::ostream& out, const ReportInputs& in) {
  out << "\n## Figures\n\n";
  for (const auto& f : in.figures) out << "![" << f << "](" << f << ")\n\n";
}

}  // namespace

std::string format_h(double m) { return fmt("%.4f", m); }
std::string format_v(double v) { return fmt("%.3f", v); }

std::string verdict_counts_text(const VerdictCounts& c) {
  return "better in " + std::to_string(c.better) + ", worse in " + std::to_string(c.worse) + ", no difference in " +
         std::to_string(c.no_difference) + " of " + std::to_string(c.compared);
}

std::string verdicts_text(const PairedDifference& d, const std::vector<std::string>& targets) {
  std::vector<std::string> parts;
  for (size_t k = 0; k < targets.size() && k < 4; ++k) parts.push_back(targets[k] + " " + verdict_name(d.verdict[k]));
  return join(parts, " · ");
}

std::vector<SquaredErrors> tracking_per_trial(const std::vector<TrialLog>& logs, const std::string& task,
                                              const std::string& condition, const std::string& driver) {
  std::vector<const TrialLog*> mine;
  for (const auto& l : logs)
    if (l.task == task && l.condition == condition && l.driver == driver) mine.push_back(&l);
  std::sort(mine.begin(), mine.end(), [](const TrialLog* a, const TrialLog* b) { return a->index < b->index; });
  std::vector<SquaredErrors> out;
  for (const auto* l : mine) {
    SquaredErrors e;
    for (int k = 0; k < 3; ++k) e.sum[k] = l->tracking_sum[k];
    e.ticks = l->tracking_ticks;
    out.push_back(e);
  }
  return out;
}

std::string paper_report(const PaperSuiteResult& result, const PaperConfig& paper, const TrialRules& rules,
                         const PaperPlan& plan, const CrossTransfer& cross, const std::vector<std::string>& figures) {
  const ReportInputs in{result, paper, rules, plan, cross, figures};
  std::ostringstream out;
  write_preamble(out, in);
  write_walking_tracking(out, in);
  write_walking_estimation(out, in);
  write_walking_ablations(out, in);
  learned_table(out, result, plan, figures);
  write_shadow_table(out, in);
  write_shadow_comparison(out, in);
  write_cross_transfer(out, in);
  std::vector<std::string> separations;
  write_success_rates(out, in, separations);
  write_reset(out, in);
  write_separations(out, separations);
  write_leak_check(out, in);
  write_failures(out, in);
  write_unavailable(out, in);
  write_figures(out, in);
  return out.str();
}

}  // namespace set
