#include "engine/lab/evaluation/paper_plan.h"

#include <algorithm>
#include <map>

#include "common/text.h"
#include "engine/policy/learned_walk.h"
#include "engine/policy/skill_table.h"
#include "engine/robot/estimator_factory.h"
#include "estimator/registry/registry.h"
#include "estimator/io/format_error.h"

namespace set {

namespace fs = std::filesystem;

std::vector<DriverRow> paper_drivers(const std::vector<std::string>& extra) {
  std::vector<DriverRow> rows;
  for (const auto& kind : estimator_kind_table())
    if (kind.made != EstimatorKind::Made::ByEpisode && !kind.paper_label.empty()) rows.push_back({kind.paper_label, kind.name});
  for (const auto& name : extra) rows.push_back({name, name});
  for (const std::string name : {"none", "truth"}) rows.push_back({find_estimator_kind(name)->paper_label, name});
  return rows;
}

std::vector<std::string> shadow_kinds() {
  using Made = EstimatorKind::Made;
  return estimator_kind_names([](const EstimatorKind& k) { return k.made != Made::ByEpisode && k.made != Made::FromFile; });
}

std::vector<std::string> jump_tasks() { return skill_names(); }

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

// Each estimator kind the suite may load, resolved by the factory (notes for those without weights).
void resolve_estimators(const fs::path& root, PaperPlan& plan) {
  // Every paper row's kind, every kind scored in shadow, the distillation rows' and the learned rows'.
  std::vector<std::string> kinds;
  for (const auto& row : plan.drivers) add_unique(kinds, row.kind);
  for (const auto& kind : plan.shadow) add_unique(kinds, kind);
  for (const std::string kind : {"set:all", "mlp:all"}) add_unique(kinds, kind);
  for (const auto& kind : learned_row_estimators()) add_unique(kinds, kind);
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
}

// The per-task variants and the ablations that have weights in assets/weights/.
void find_variants(const fs::path& root, PaperPlan& plan) {
  for (const auto& row : plan.drivers)  // the learned kinds of the paper's rows, by training task
    for (const auto& task : is_learned_kind(row.kind) ? weight_tasks() : std::vector<std::string>{}) {
      std::error_code ec;
      if (fs::exists(weight_file(root, row.kind, task), ec)) plan.variants.push_back(row.kind + ":" + task);
    }
  for (const auto& variant : ablation_variants()) {
    std::error_code ec;
    if (fs::exists(weight_file(root, "set", variant), ec)) plan.ablations.push_back("set:" + variant);
  }
}

void note_missing_skills(const PolicyConfig& policy, PaperPlan& plan) {
  Policy probe(policy);
  for (const auto& task : jump_tasks()) {
    plan.skill_missing[task] =
        probe.skill_available(*skill_from_name(task)) ? "" : "not available: the policy has no " + task + " skill yet";
  }
}

// The learned policies the I-learned rows drive, each loaded once; why a policy does not load.
struct LearnedPolicies {
  std::map<std::string, PolicyConfig> loaded;
  std::map<std::string, std::string> missing;  // policy -> why it does not load
};

LearnedPolicies load_learned_policies(const fs::path& root, const PolicyConfig& policy) {
  LearnedPolicies out;
  for (const auto& row : learned_rows()) {
    if (out.loaded.count(row.policy) || out.missing.count(row.policy)) continue;
    const fs::path file = learned_policy_file(root, row.policy);
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      out.missing[row.policy] = "no policy file " + file.filename().string() +
                                " (docs/learned-policy.md: set-inspector train --policy rl-walk ...)";
      continue;
    }
    try {
      PolicyConfig p = policy;
      p.learned_walk = load_learned_walk(file);
      out.loaded[row.policy] = p;
    } catch (const FormatError& e) {
      out.missing[row.policy] = std::string("policy not loaded: ") + e.what();
    }
  }
  return out;
}

// Adds the plan's runs table by table: each run's spec from its task's scenario file (read once);
// a run of a table not selected is planned as left out.
class PaperPlanner {
 public:
  PaperPlanner(const fs::path& root, PaperPlan& plan, const EngineConfig& nominal, const PaperConfig& paper, int trials,
               uint64_t seed, const std::vector<std::string>& tables)
      : root_(root),
        plan_(plan),
        nominal_(nominal),
        policy_(policy_config_for(nominal)),
        stress_(stressed(nominal, paper)),
        trials_(trials),
        seed_(seed),
        tables_(tables) {}

  const PolicyConfig& policy() const { return policy_; }

  // Table I: walking, every driver; SET, MLP and KF (and the built-ins) in shadow.
  void plan_walking() {
    table_ = "I";
    std::vector<std::string> walk_estimators;
    for (const auto& row : plan_.drivers)
      if (plan_.resolved.count(row.kind)) walk_estimators.push_back(plan_.resolved[row.kind]);
    for (const auto& row : plan_.drivers) {
      ScenarioRunSpec s = spec("walk", "nominal");
      s.estimators = walk_estimators;
      if (row.kind == "truth")
        for (const auto& a : ablations_of("walk")) s.estimators.push_back(a);
      s.driver = resolved_or_kind(row.kind);
      add(s, plan_.why_missing(row.kind));
    }
  }

  // Table I with learned policies: each on the walk scenario with its driver; the ground_true
  // policy's estimators and the KF in shadow of its runs.
  void plan_learned_walking() {
    table_ = "I-learned";
    LearnedPolicies policies = load_learned_policies(root_, policy_);
    for (const auto& row : learned_rows()) {
      ScenarioRunSpec s = spec("walk", "nominal");
      s.task = learned_walk_task(row.policy);
      s.policy_name = row.policy;
      if (policies.loaded.count(row.policy)) s.policy = policies.loaded[row.policy];
      s.driver = resolved_or_kind(row.driver);
      if (row.driver == "truth") {
        s.estimators = {"truth", "kf"};
        for (const auto& kind : learned_row_estimators())
          if (plan_.resolved.count(kind)) s.estimators.push_back(plan_.resolved[kind]);
      } else {
        s.estimators = {s.driver};
      }
      const auto missing = policies.missing.find(row.policy);
      add(s, missing != policies.missing.end() ? missing->second : plan_.why_missing(row.driver));
    }
  }

  // Table II and Fig. 4: truth driving the jump tasks, every learned variant and the KF in shadow,
  // each SET also teacher-forced.
  void plan_jump_shadows() {
    table_ = "II";
    for (const auto& task : jump_tasks()) {
      ScenarioRunSpec s = spec(task, "nominal");
      // The kinds without weights (kf), the learned kinds without a paper row as they resolve
      // (set-tf), then the paper rows' learned kinds by training task.
      s.estimators = {"truth"};
      for (const auto& kind : plan_.shadow)
        if (!is_learned_kind(kind)) s.estimators.push_back(kind);
      for (const auto& kind : plan_.shadow)
        if (is_learned_kind(kind) && find_estimator_kind(kind)->paper_label.empty() && plan_.resolved.count(kind))
          s.estimators.push_back(plan_.resolved[kind]);
      for (const auto& v : plan_.variants) s.estimators.push_back(v);
      for (const auto& a : ablations_of(task)) s.estimators.push_back(a);
      s.driver = "truth";
      s.teacher_forced = true;
      add(s, plan_.skill_missing[task]);
    }
  }

  // Table III: success under the stress condition with each driver; distillation with the all
  // estimators; reset after induced falls.
  void plan_stress() {
    table_ = "III";
    for (const auto& task : jump_tasks())
      for (const auto& row : plan_.drivers) {
        ScenarioRunSpec s = spec(task, "stress");
        s.driver = resolved_or_kind(row.kind);
        s.estimators = {s.driver};
        std::string why = plan_.skill_missing[task];
        add(s, why.empty() ? plan_.why_missing(row.kind) : why);
      }
    for (const auto& task : jump_tasks())
      for (const std::string kind : {"set:all", "mlp:all"}) {
        ScenarioRunSpec s = spec(task, "stress");
        s.task = "distillation-" + task;
        s.driver = kind;
        s.estimators = {kind};
        std::string why = plan_.skill_missing[task];
        add(s, why.empty() ? plan_.why_missing(kind) : why);
      }
    for (const auto& row : plan_.drivers) {
      ScenarioRunSpec s = spec("reset", "stress");
      s.driver = resolved_or_kind(row.kind);
      s.estimators = {s.driver};
      add(s, plan_.why_missing(row.kind));
    }
  }

 private:
  ScenarioRunSpec spec(const std::string& task, const std::string& condition) {
    ScenarioRunSpec s;
    s.engine = condition == "stress" ? stress_ : nominal_;
    s.policy = policy_;
    s.task = task;
    s.condition = condition;
    const fs::path file = root_ / "configs" / "scenarios" / (task + ".json");
    s.source = file.string();
    auto [it, fresh] = scenario_files_.try_emplace(task);
    if (fresh) it->second = read_scenario_json(file);
    s.scenario = it->second;
    s.trials = trials_;
    s.seed = seed_;
    return s;
  }

  void add(ScenarioRunSpec s, std::string why) {
    if (!table_selected(tables_, table_)) why = "left out (--tables " + join(tables_, ",") + ")";
    if (why.empty())
      for (const auto& e : s.estimators) add_unique(plan_.all_estimators, e);
    plan_.runs.push_back({std::move(s), why});
  }

  std::string resolved_or_kind(const std::string& kind) const {
    const auto it = plan_.resolved.find(kind);
    return it != plan_.resolved.end() ? it->second : kind;
  }

  // The ablations scored on a task's truth run.
  std::vector<std::string> ablations_of(const std::string& task) const {
    std::vector<std::string> names;
    for (const auto& a : plan_.ablations)
      if (a.rfind("set:" + task + "-", 0) == 0) names.push_back(a);
    return names;
  }

  const fs::path& root_;
  PaperPlan& plan_;
  const EngineConfig nominal_;
  const PolicyConfig policy_;
  const EngineConfig stress_;
  const int trials_;
  const uint64_t seed_;
  const std::vector<std::string>& tables_;
  std::map<std::string, nlohmann::json> scenario_files_;  // each task's file, read once
  std::string table_;                                     // the table the runs added next belong to
};

}  // namespace

PaperPlan plan_paper_suite(const fs::path& root, const PaperConfig& paper, int trials, uint64_t seed,
                           const std::vector<std::string>& tables, const std::vector<std::string>& extra) {
  PaperPlan plan;
  plan.drivers = paper_drivers(extra);
  plan.shadow = shadow_kinds();
  plan.shadow.insert(plan.shadow.end(), extra.begin(), extra.end());
  PaperPlanner planner(root, plan, load_engine_config(root), paper, trials, seed, tables);
  resolve_estimators(root, plan);
  find_variants(root, plan);
  note_missing_skills(planner.policy(), plan);
  planner.plan_walking();
  planner.plan_learned_walking();
  planner.plan_jump_shadows();
  planner.plan_stress();
  return plan;
}

CrossTransfer cross_transfer(const std::vector<RunResult>& runs, const PaperPlan& plan) {
  CrossTransfer c;
  c.applied_to = jump_tasks();
  c.trained_on = c.applied_to;
  c.trained_on.insert(c.trained_on.end(), {"all", "walk"});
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
