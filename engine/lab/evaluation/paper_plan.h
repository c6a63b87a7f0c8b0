#pragma once
// What eval --suite paper runs, table by table, and what it cannot run and why (no weights, a
// skill the policy does not have yet). Estimators are named as the factory resolves them
// ("set" -> "set:walk" while set:all has no weights).
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "engine/lab/evaluation/bootstrap.h"
#include "engine/lab/evaluation/paper_suite.h"

namespace set {

// The paper's rows, in its words, and the estimator names behind them, from the estimator registry
// (estimator/registry/registry.h): every kind with a paper label that is not made by the episode, in the
// registry's order (SET, MLP, KF, then registered kinds), then w/o Estimator (none) and
// Ground-true (truth).
struct DriverRow {
  std::string label, kind;  // "SET (ours)", "set"
};
// extra: estimators named beside the registry's (each a row under its own name, before the last two).
std::vector<DriverRow> paper_drivers(const std::vector<std::string>& extra = {});
// The kinds scored in shadow beside the truth in Table II: every kind that is neither made by the
// episode nor named by a file (torch:MODULE.pt), in the registry's order (set, set-tf, mlp, kf, then
// registered kinds).
std::vector<std::string> shadow_kinds();
std::vector<std::string> jump_tasks();  // every skill of the skill table: jump, backflip, sideflip

// Table I with learned policies (PPO, docs/learned-policy.md): each row a policy and what drives
// it. Ground-true, SET and MLP are the ground_true policy fed by the truth or by an estimator
// trained on its own rollouts; Implicit and w/o Estimator are policies trained without o' (no
// estimator: driver none).
struct LearnedRow {
  std::string label, policy, driver;  // "SET (ours)", "rl-walk", "set:rl-walk"
};
const std::vector<LearnedRow>& learned_rows();
// The estimators the learned rows drive with (set:rl-walk, mlp:rl-walk): the rows' drivers that
// are not built in.
const std::vector<std::string>& learned_row_estimators();
// The task name of a learned policy's walk runs: "walk-<policy>".
std::string learned_walk_task(const std::string& policy);

// The suite's tables, each a part of the plan --tables can select: I (walking, the model-based
// controller), I-learned (walking, the learned policies, and their training curves), II (shadow
// RMSE on the jump tasks, Fig. 4), III (success under stress, distillation, reset).
const std::vector<std::string>& paper_tables();
bool is_paper_table(const std::string& table);
// Whether table is among the selected (an empty selection is every table).
bool table_selected(const std::vector<std::string>& selected, const std::string& table);

struct PaperPlan {
  // The rows of Tables I and III: paper_drivers() with the extra estimators (each under its own
  // name, e.g. torch:gru.pt) before w/o Estimator and Ground-true; and the estimators scored in
  // shadow in Table II: shadow_kinds() and the extra ones.
  std::vector<DriverRow> drivers;
  std::vector<std::string> shadow;
  std::vector<PlannedRun> runs;
  std::vector<std::string> notes;
  std::map<std::string, std::string> resolved;  // kind -> name, only for kinds that load
  std::vector<std::string> variants;            // set:<task>, mlp:<task> with weights
  std::vector<std::string> ablations;           // set:walk-1e4, set:walk-h1, set:jump-nocmd with weights (shadow only)
  std::vector<std::string> all_estimators;      // everything some run loads
  std::map<std::string, std::string> skill_missing;  // task -> why (empty when the policy has it)
  // "" for kinds that resolve, else what to do: "no weights (...)"
  std::string why_missing(const std::string& kind) const;
};

// tables: the tables to run (empty: all); the runs of the others are planned as unavailable,
// "left out (--tables ...)". extra: estimators made by name beside the registry's (eval --suite
// paper --estimators, e.g. torch:MODULE.pt), each a row of Tables I and III and a shadow of Table II.
PaperPlan plan_paper_suite(const std::filesystem::path& root, const PaperConfig& paper, int trials, uint64_t seed,
                           const std::vector<std::string>& tables = {}, const std::vector<std::string>& extra = {});

// Fig. 4: estimators trained on a task (rows) applied to a task (columns), shadow RMSE per target.
// SET against MLP per target: the paired bootstrap of their RMSE difference over the same trials.
struct CrossCell {
  bool set_ok = false, mlp_ok = false;
  std::array<double, 4> set{}, mlp{};
  std::array<Verdict, 4> set_vs_mlp{};  // when both are there
  std::string why;  // when either is missing
};
// Comparisons counted by verdict.
struct VerdictCounts {
  int compared = 0, better = 0, worse = 0, no_difference = 0;
  void add(Verdict v) {
    ++compared;
    (v == Verdict::Better ? better : v == Verdict::Worse ? worse : no_difference) += 1;
  }
};
struct CrossTransfer {
  std::vector<std::string> trained_on;  // the jump tasks, all, walk
  std::vector<std::string> applied_to;  // the jump tasks
  std::vector<std::vector<CrossCell>> cells;  // [row][column]
  VerdictCounts paper;  // over the paper's 48 (rows jump..all × 3 × 4)
  VerdictCounts walk;   // the walk row
};
CrossTransfer cross_transfer(const std::vector<RunResult>& runs, const PaperPlan& plan);

}  // namespace set
