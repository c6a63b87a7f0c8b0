#include "engine/lab/evaluation/paper_plan.h"

#include <algorithm>
#include <map>

#include "common/text.h"
#include "engine/policy/learned_walk.h"
#include "engine/robot/estimator_factory.h"
#include "estimator/io/format_error.h"

namespace set {

namespace fs = std::filesystem;

const std::vector<DriverRow>& paper_drivers() {
  static const std::vector<DriverRow> rows = {
      {"SET (ours)", "set"}, {"MLP", "mlp"}, {"KF", "kf"}, {"w/o Estimator", "none"}, {"Ground-true", "truth"}};
  return rows;
}

const std::vector<std::string>& jump_tasks() {
  static const std::vector<std::string> tasks = {"jump", "backflip", "sideflip"};
  return tasks;
}

const std::vector<LearnedRow>& learned_rows() {
  static const std::vector<LearnedRow> rows = {{"Ground-true", "rl-walk", "truth"},
                                               {"SET (ours)", "rl-walk", "set:rl-walk"},
                                               {"MLP", "rl-walk", "mlp:rl-walk"},
                                               {"Implicit", "rl-walk-implicit", "none"},
                                               {"w/o Estimator", "rl-walk-blind", "none"}};
  return rows;
}

const std::vector<std::string>& learned_row_estimators() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& row : learned_rows())
      if (!is_builtin_estimator(row.driver)) out.push_back(row.driver);
    return out;
  }();
  return names;
}

std::string learned_walk_task(const std::string& policy) { return "walk-" + policy; }

const std::vector<std::string>& paper_tables() {
  static const std::vector<std::string> tables = {"I", "I-learned", "II", "III"};
  return tables;
}

bool is_paper_table(const std::string& table) {
  return std::find(paper_tables().begin(), paper_tables().end(), table) != paper_tables().end();
}

bool table_selected(const std::vector<std::string>& selected, const std::string& table) {
  return selected.empty() || std::find(selected.begin(), selected.end(), table) != selected.end();
}

std::string PaperPlan::why_missing(const std::string& kind) const {
  if (resolved.count(kind)) return "";
  return "no weights (collect a dataset, then `set-inspector train --model " + parse_estimator_name(kind).kind +
         " ...` into assets/weights/)";
}

namespace {

void add_unique(std::vector<std::string>& list, const std::string& name) {
  if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
}

}  // namespace

PaperPlan plan_paper_suite(const fs::path& root, const PaperConfig& paper, int trials, uint64_t seed,
                           const std::vector<std::string>& tables) {
  PaperPlan plan;
  EngineConfig nominal = load_engine_config(root);
  const PolicyConfig policy = policy_config_for(nominal);
  const EngineConfig stress = stressed(nominal, paper);
  std::vector<std::string> kinds = {"set", "mlp", "set-tf", "kf", "truth", "none", "set:all", "mlp:all"};
  kinds.insert(kinds.end(), learned_row_estimators().begin(), learned_row_estimators().end());
  for (const std::string& kind : kinds) {
    if (is_builtin_estimator(kind)) {
      plan.resolved[kind] = kind;
      continue;
    }
    try {
      MadeEstimator made = make_estimator(kind, root);
      plan.resolved[kind] = made.name;
      for (const auto& n : made.notes) plan.notes.push_back(n);
    } catch (const EstimatorError&) {
      const EstimatorName n = parse_estimator_name(kind);
      plan.notes.push_back(kind + ": no weights in assets/weights/ (" +
                           weight_file(root, n.kind, n.task.empty() ? "all" : n.task).filename().string() +
                           (kind.find(':') == std::string::npos ? " or any variant" : "") + ")");
    }
  }
  for (const std::string kind : {"set", "mlp"})
    for (const auto& task : weight_tasks()) {
      std::error_code ec;
      if (fs::exists(weight_file(root, kind, task), ec)) plan.variants.push_back(kind + ":" + task);
    }
  for (const auto& variant : ablation_variants()) {
    std::error_code ec;
    if (fs::exists(weight_file(root, "set", variant), ec)) plan.ablations.push_back("set:" + variant);
  }
  auto ablations_of = [&](const std::string& task) {  // the ablations scored on a task's truth run
    std::vector<std::string> names;
    for (const auto& a : plan.ablations)
      if (a.rfind("set:" + task + "-", 0) == 0) names.push_back(a);
    return names;
  };
  Policy probe(policy);
  for (const auto& task : jump_tasks()) {
    plan.skill_missing[task] =
        probe.skill_available(*skill_from_name(task)) ? "" : "not available: the policy has no " + task + " skill yet";
  }

  std::map<std::string, nlohmann::json> scenario_files;  // each task's file, read once
  auto spec_for = [&](const std::string& task, const std::string& condition) {
    ScenarioRunSpec s;
    s.engine = condition == "stress" ? stress : nominal;
    s.policy = policy;
    s.task = task;
    s.condition = condition;
    const fs::path file = root / "configs" / "scenarios" / (task + ".json");
    s.source = file.string();
    auto [it, fresh] = scenario_files.try_emplace(task);
    if (fresh) it->second = read_scenario_json(file);
    s.scenario = it->second;
    s.trials = trials;
    s.seed = seed;
    return s;
  };
  std::string table;  // the table the runs added next belong to
  auto add = [&](ScenarioRunSpec s, std::string why) {
    if (!table_selected(tables, table)) why = "left out (--tables " + join(tables, ",") + ")";
    if (why.empty())
      for (const auto& e : s.estimators) add_unique(plan.all_estimators, e);
    plan.runs.push_back({std::move(s), why});
  };

  // Table I: walking, every driver; SET, MLP and KF (and the built-ins) in shadow.
  table = "I";
  std::vector<std::string> walk_estimators;
  for (const auto& row : paper_drivers())
    if (plan.resolved.count(row.kind)) walk_estimators.push_back(plan.resolved[row.kind]);
  for (const auto& row : paper_drivers()) {
    ScenarioRunSpec s = spec_for("walk", "nominal");
    s.estimators = walk_estimators;
    if (row.kind == "truth")
      for (const auto& a : ablations_of("walk")) s.estimators.push_back(a);
    s.driver = plan.resolved.count(row.kind) ? plan.resolved[row.kind] : row.kind;
    add(s, plan.why_missing(row.kind));
  }
  // Table I with learned policies: each on the walk scenario with its driver; the ground_true
  // policy's estimators and the KF in shadow of its runs.
  table = "I-learned";
  std::map<std::string, std::string> policy_missing;  // policy -> why it does not load
  std::map<std::string, PolicyConfig> learned_policies;
  for (const auto& row : learned_rows()) {
    if (learned_policies.count(row.policy) || policy_missing.count(row.policy)) continue;
    const fs::path file = learned_policy_file(root, row.policy);
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      policy_missing[row.policy] = "no policy file " + file.filename().string() +
                                   " (docs/learned-policy.md: set-inspector train --policy rl-walk ...)";
      continue;
    }
    try {
      PolicyConfig p = policy;
      p.learned_walk = load_learned_walk(file);
      learned_policies[row.policy] = p;
    } catch (const FormatError& e) {
      policy_missing[row.policy] = std::string("policy not loaded: ") + e.what();
    }
  }
  for (const auto& row : learned_rows()) {
    ScenarioRunSpec s = spec_for("walk", "nominal");
    s.task = learned_walk_task(row.policy);
    s.policy_name = row.policy;
    if (learned_policies.count(row.policy)) s.policy = learned_policies[row.policy];
    s.driver = plan.resolved.count(row.driver) ? plan.resolved[row.driver] : row.driver;
    if (row.driver == "truth") {
      s.estimators = {"truth", "kf"};
      for (const auto& kind : learned_row_estimators())
        if (plan.resolved.count(kind)) s.estimators.push_back(plan.resolved[kind]);
    } else {
      s.estimators = {s.driver};
    }
    const auto missing = policy_missing.find(row.policy);
    add(s, missing != policy_missing.end() ? missing->second : plan.why_missing(row.driver));
  }

  // Table II and Fig. 4: truth driving the jump tasks, every learned variant and the KF in shadow,
  // each SET also teacher-forced.
  table = "II";
  for (const auto& task : jump_tasks()) {
    ScenarioRunSpec s = spec_for(task, "nominal");
    s.estimators = {"truth", "kf"};
    if (plan.resolved.count("set-tf")) s.estimators.push_back(plan.resolved["set-tf"]);
    for (const auto& v : plan.variants) s.estimators.push_back(v);
    for (const auto& a : ablations_of(task)) s.estimators.push_back(a);
    s.driver = "truth";
    s.teacher_forced = true;
    add(s, plan.skill_missing[task]);
  }
  // Table III: success under the stress condition with each driver; distillation with the all
  // estimators; reset after induced falls.
  table = "III";
  for (const auto& task : jump_tasks())
    for (const auto& row : paper_drivers()) {
      ScenarioRunSpec s = spec_for(task, "stress");
      s.driver = plan.resolved.count(row.kind) ? plan.resolved[row.kind] : row.kind;
      s.estimators = {s.driver};
      std::string why = plan.skill_missing[task];
      add(s, why.empty() ? plan.why_missing(row.kind) : why);
    }
  for (const auto& task : jump_tasks())
    for (const std::string kind : {"set:all", "mlp:all"}) {
      ScenarioRunSpec s = spec_for(task, "stress");
      s.task = "distillation-" + task;
      s.driver = kind;
      s.estimators = {kind};
      std::string why = plan.skill_missing[task];
      add(s, why.empty() ? plan.why_missing(kind) : why);
    }
  for (const auto& row : paper_drivers()) {
    ScenarioRunSpec s = spec_for("reset", "stress");
    s.driver = plan.resolved.count(row.kind) ? plan.resolved[row.kind] : row.kind;
    s.estimators = {s.driver};
    add(s, plan.why_missing(row.kind));
  }
  return plan;
}

CrossTransfer cross_transfer(const std::vector<RunResult>& runs, const PaperPlan& plan) {
  CrossTransfer c;
  c.cells.assign(c.trained_on.size(), std::vector<CrossCell>(c.applied_to.size()));
  for (size_t col = 0; col < c.applied_to.size(); ++col) {
    const RunResult* run = nullptr;
    for (const auto& r : runs)
      if (r.task == c.applied_to[col] && r.condition == "nominal" && r.estimator == "truth") run = &r;
    for (size_t row = 0; row < c.trained_on.size(); ++row) {
      CrossCell& cell = c.cells[row][col];
      const std::string set = "set:" + c.trained_on[row], mlp = "mlp:" + c.trained_on[row];
      if (!run) {
        auto it = plan.skill_missing.find(c.applied_to[col]);
        cell.why = it != plan.skill_missing.end() && !it->second.empty() ? "skill not built" : "not run";
        continue;
      }
      if (run->shadow_rmse.count(set)) cell.set_ok = true, cell.set = run->shadow_rmse.at(set);
      if (run->shadow_rmse.count(mlp)) cell.mlp_ok = true, cell.mlp = run->shadow_rmse.at(mlp);
      if (!cell.set_ok || !cell.mlp_ok) {
        cell.why = "no weights";
        continue;
      }
      const PairedDifference d =
          paired_rmse_difference(run->shadow_per_trial.at(set), run->shadow_per_trial.at(mlp), run_bootstrap(run->seed));
      cell.set_vs_mlp = d.verdict;
      for (int k = 0; k < 4; ++k) (c.trained_on[row] == "walk" ? c.walk : c.paper).add(d.verdict[k]);
    }
  }
  return c;
}

}  // namespace set
