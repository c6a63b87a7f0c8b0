// eval --suite paper at small N (the CI version of the suite; one test, so the suite runs once):
// every figure of report.md and
// results.json is recomputed here from the raw per-trial logs (trials.jsonl), so the report cannot
// drift from the data.
#include "engine/lab/evaluation/paper_report.h"

#include <cmath>
#include <map>
#include <sstream>

#include "common/text.h"
#include "engine/lab/evaluation/paper_plan.h"
#include "tests/lab/eval_support.h"

namespace set {
namespace {

using namespace set::eval_test;

struct Suite {
  TempDir dir;
  PaperSuiteResult result;
  std::string report;
  nlohmann::json results;
  std::vector<TrialLog> logs;
};

Suite& suite() {
  static Suite* s = [] {
    auto* s = new Suite;
    PaperSuiteOptions o;
    o.root = project_root();
    o.out = s->dir.path / "report";
    o.trials = 1;
    o.seed = 5;
    o.threads = 2;
    o.progress = false;
    s->result = run_paper_suite(o);
    std::ifstream in(o.out / "report.md");
    std::stringstream text;
    text << in.rdbuf();
    s->report = text.str();
    s->results = nlohmann::json::parse(std::ifstream(o.out / "results.json"));
    s->logs = read_trials_jsonl(o.out / "trials.jsonl");
    return s;
  }();
  return *s;
}

// --- recomputation from the logs, independent of engine/lab/evaluation/eval_results.cpp ---

std::vector<const TrialLog*> logs_of(const std::string& task, const std::string& condition, const std::string& driver) {
  std::vector<const TrialLog*> out;
  for (const auto& l : suite().logs)
    if (l.task == task && l.condition == condition && l.driver == driver) out.push_back(&l);
  return out;
}

struct Recomputed {
  std::array<double, 4> rmse{};
  int64_t ticks = 0;
};
Recomputed rmse_of(const std::vector<const TrialLog*>& logs, const std::string& name, bool window) {
  Recomputed r;
  std::array<double, 4> sum{};
  for (const auto* l : logs)
    for (const auto& e : l->estimators)
      if (e.name == name) {
        const SquaredErrors& s = window ? e.window : e.whole;
        for (int k = 0; k < 4; ++k) sum[k] += s.sum[k];
        r.ticks += s.ticks;
      }
  for (int k = 0; k < 4; ++k) r.rmse[k] = r.ticks ? std::sqrt(sum[k] / r.ticks) : 0.0;
  return r;
}

// The eval seed of a run, as results.json records it (the seed of its bootstrap).
uint64_t run_seed(const std::string& task, const std::string& condition, const std::string& driver) {
  for (const auto& run : suite().results["runs"])
    if (run["task"] == task && run["condition"] == condition && run["estimator"] == driver) return run["seed"];
  ADD_FAILURE() << "no run " << task << " " << condition << " " << driver;
  return 0;
}

// Each trial's errors of one estimator, in trial order (the bootstrap's unit).
std::vector<SquaredErrors> per_trial(const std::vector<const TrialLog*>& logs, const std::string& name, bool window) {
  std::vector<SquaredErrors> out;
  for (const auto* l : logs)
    for (const auto& e : l->estimators)
      if (e.name == name) out.push_back(window ? e.window : e.whole);
  return out;
}

std::array<double, 2> wilson(int k, int n) {
  if (n == 0) return {0, 1};
  const double z = 1.959964, p = static_cast<double>(k) / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n), half = z * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

// --- reading report.md ---

std::vector<std::string> split_row(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line.substr(1));
  std::string cell;
  while (std::getline(in, cell, '|')) {
    const auto a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return cells;
}

// The first table row after the heading `section` whose leading cells are `keys`.
std::vector<std::string> row(const std::string& section, const std::vector<std::string>& keys) {
  const std::string& report = suite().report;
  size_t at = report.find(section);
  EXPECT_NE(at, std::string::npos) << section;
  std::stringstream in(report.substr(at == std::string::npos ? 0 : at));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] != '|') continue;
    auto cells = split_row(line);
    if (cells.size() >= keys.size() && std::equal(keys.begin(), keys.end(), cells.begin())) return cells;
  }
  ADD_FAILURE() << "no row " << testing::PrintToString(keys) << " after " << section;
  return std::vector<std::string>(20);
}

// The printed number equals the value to the digits printed.
void expect_printed(const std::string& cell, double value) {
  const auto dot = cell.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(cell.size() - dot - 1);
  double printed = 0;
  try {
    printed = std::stod(cell);
  } catch (...) {
    ADD_FAILURE() << "'" << cell << "' is not a number (expected " << value << ")";
    return;
  }
  EXPECT_LE(std::abs(printed - value), 0.5 * std::pow(10.0, -decimals) + 1e-12) << cell << " vs " << value;
}

std::string resolved(const std::string& kind) {
  auto it = suite().result.resolved.find(kind);
  return it == suite().result.resolved.end() ? kind : it->second;
}

const std::string kTable1 = "## Table I", kTable2 = "## Table II", kFig4 = "## Fig. 4", kTable3 = "## Table III",
                  kReset = "Reset (`configs/scenarios/reset.json`";

void StatesNAndWallTimeAndWritesTheRawLogs() {
  Suite& s = suite();
  EXPECT_NE(s.report.find("N = 1 trials per cell"), std::string::npos);
  size_t planned = 0;
  for (const auto& p : s.result.plan) planned += p.unavailable.empty();
  EXPECT_EQ(s.result.runs.size(), planned);
  EXPECT_EQ(s.logs.size(), planned) << "one record per trial (N = 1)";
  EXPECT_EQ(s.results["runs"].size(), planned);
  EXPECT_TRUE(s.results.contains("weights"));
  EXPECT_GT(s.results["wall_seconds"].get<double>(), 0.0);
  EXPECT_EQ(s.results["threads"], 2);
  EXPECT_NE(s.report.find("\nWall time: "), std::string::npos) << "on a line of its own";
}

// Each trial's tracking errors (vx, vy, yaw rate), in trial order: the unit of the paired comparison.
std::vector<SquaredErrors> tracking_of(const std::vector<const TrialLog*>& logs) {
  std::vector<SquaredErrors> out;
  for (const auto* l : logs) {
    SquaredErrors e;
    for (int k = 0; k < 3; ++k) e.sum[k] = l->tracking_sum[k];
    e.ticks = l->tracking_ticks;
    out.push_back(e);
  }
  return out;
}

// A driver's row: the trial count, the falls and the tracking RMSE (vx, vy, yaw) from cells[at] on.
void expect_tracking_row(const std::vector<std::string>& cells, size_t at, const std::vector<const TrialLog*>& logs) {
  EXPECT_EQ(cells[at], std::to_string(logs.size()));
  int falls = 0;
  std::array<double, 3> sum{};
  int64_t ticks = 0;
  for (const auto* l : logs) {
    falls += l->fell;
    for (int k = 0; k < 3; ++k) sum[k] += l->tracking_sum[k];
    ticks += l->tracking_ticks;
  }
  EXPECT_EQ(cells[at + 1], std::to_string(falls));
  for (int k = 0; k < 3; ++k) expect_printed(cells[at + 2 + k], std::sqrt(sum[k] / ticks));
}

void TableOneTrackingIsRecomputedFromTheLogs() {
  for (const auto& d : paper_drivers()) {
    const std::string name = resolved(d.kind);
    auto logs = logs_of("walk", "nominal", name);
    auto cells = row(kTable1, {d.label, name});
    if (logs.empty()) {
      EXPECT_EQ(cells[2], "—") << d.label << " has no run, and says why";
      continue;
    }
    expect_tracking_row(cells, 2, logs);
    // Against the truth-driven run, trial by trial (the same episodes).
    const std::string paired =
        d.kind == "truth"
            ? "—"
            : verdicts_text(paired_rmse_difference(tracking_of(logs), tracking_of(logs_of("walk", "nominal", "truth")),
                                                   run_bootstrap(run_seed("walk", "nominal", name))),
                            {"vx", "vy", "yaw"});
    EXPECT_EQ(cells[7], paired) << d.label;
  }
  EXPECT_NE(row(kTable1, {"Implicit"})[4].find("learned policy"), std::string::npos);
}

void TableOneEstimationErrorsAreRecomputedFromTheLogs() {
  for (const auto& d : paper_drivers()) {
    if (d.kind == "truth" || d.kind == "none") continue;
    const std::string name = resolved(d.kind);
    auto cells = row("Estimation error", {d.label, name});
    auto truth_logs = logs_of("walk", "nominal", "truth"), own = logs_of("walk", "nominal", name);
    if (own.empty()) {
      EXPECT_NE(cells[2].find("no weights"), std::string::npos) << cells[2];
      continue;
    }
    auto shadow = rmse_of(truth_logs, name, false), loop = rmse_of(own, name, false);
    for (int k = 0; k < 4; ++k) expect_printed(cells[2 + k], shadow.rmse[k]);
    expect_printed(cells[6], loop.rmse[1]);
    expect_printed(cells[7], loop.rmse[2]);
    const std::string set = resolved("set");
    EXPECT_EQ(cells[8], d.kind == "set"
                            ? "—"
                            : verdicts_text(paired_rmse_difference(per_trial(truth_logs, set, false),
                                                                   per_trial(truth_logs, name, false),
                                                                   run_bootstrap(run_seed("walk", "nominal", "truth"))),
                                            {"h", "vx", "vy", "vz"}))
        << d.label;
  }
}

// Table I with learned policies: each row's tracking, falls and paired verdict against the
// ground_true policy's truth-driven run; the paper's ordering, step by step; the estimators'
// shadow errors on that run.
void LearnedTableOneIsRecomputedFromTheLogs() {
  const std::string section = "## Table I with learned policies";
  const std::string truth_task = learned_walk_task("rl-walk");
  const auto truth_logs = logs_of(truth_task, "nominal", "truth");
  std::map<std::string, std::vector<const TrialLog*>> of;  // by row label
  int measured = 0;
  for (const auto& r : learned_rows()) {
    const std::string driver = resolved(r.driver);
    auto cells = row(section, {r.label, r.policy, driver});
    auto logs = logs_of(learned_walk_task(r.policy), "nominal", driver);
    if (logs.empty()) {
      EXPECT_EQ(cells[3], "—") << r.label << " has no run, and says why: " << cells[5];
      EXPECT_FALSE(cells[5].empty());
      continue;
    }
    ++measured;
    of[r.label] = logs;
    expect_tracking_row(cells, 3, logs);
    if (r.driver != "truth" && !truth_logs.empty()) {
      EXPECT_EQ(cells[8], verdicts_text(paired_rmse_difference(tracking_of(logs), tracking_of(truth_logs),
                                                               run_bootstrap(run_seed(truth_task, "nominal", "truth"))),
                                        {"vx", "vy", "yaw"}))
          << r.label;
    }
  }
  EXPECT_EQ(measured, 5) << "the shipped policies and their estimators give every row";
  // Each step of the ordering: the paired difference, its interval and whether it holds.
  const std::vector<std::array<std::string, 3>> claims = {{"SET (ours)", "Ground-true", "no difference"},
                                                          {"SET (ours)", "MLP", "better"},
                                                          {"MLP", "Implicit", "better"},
                                                          {"MLP", "w/o Estimator", "better"}};
  for (const auto& [a, b, expected] : claims) {
    if (!of.count(a) || !of.count(b)) continue;
    const PairedDifference d = paired_rmse_difference(tracking_of(of[a]), tracking_of(of[b]),
                                                      run_bootstrap(run_seed(truth_task, "nominal", "truth")));
    std::string line = "(" + a + " − " + b + "): ";
    const bool can_tell = static_cast<int>(of[a].size()) >= BootstrapOptions{}.min_trials_for_verdict;
    for (int k = 0; k < 2; ++k) {
      char text[96];
      std::snprintf(text, sizeof text, "%s%s %+.3f [%+.3f, %+.3f]: %s", k == 0 ? "" : "; ", k == 0 ? "vx" : "vy",
                    d.difference[k], d.interval[k].lo, d.interval[k].hi,
                    !can_tell                                ? "too few trials to tell"
                    : verdict_name(d.verdict[k]) == expected ? "confirmed"
                                                             : "refuted");
      line += text;
    }
    EXPECT_NE(suite().report.find(line + "\n"), std::string::npos) << line;
  }
  for (const std::string kind : {"set:rl-walk", "mlp:rl-walk", "kf"}) {
    auto shadow = rmse_of(truth_logs, kind, false);
    auto cells = row("Estimation error on the ground_true policy", {kind});
    if (shadow.ticks == 0) continue;
    for (int k = 0; k < 4; ++k) expect_printed(cells[1 + k], shadow.rmse[k]);
    if (auto own = logs_of(truth_task, "nominal", kind); !own.empty()) {
      expect_printed(cells[5], rmse_of(own, kind, false).rmse[1]);
      expect_printed(cells[6], rmse_of(own, kind, false).rmse[2]);
    }
  }
  EXPECT_NE(suite().report.find("fig3-training-curves.png"), std::string::npos) << "the shipped runs' curves";
}

// --tables: the runs of the tables left out are planned unavailable and say so.
void TablesSelectTheRunsTheyName() {
  const PaperPlan plan = plan_paper_suite(project_root(), paper_config(project_root()), 1, 5, {"I-learned"});
  int learned = 0;
  for (const auto& p : plan.runs) {
    const bool mine = p.spec.task.rfind("walk-rl-walk", 0) == 0;
    learned += mine;
    if (!mine) {
      EXPECT_EQ(p.unavailable, "left out (--tables I-learned)") << p.spec.task << " " << p.spec.driver;
    }
  }
  EXPECT_EQ(learned, static_cast<int>(learned_rows().size()));
  EXPECT_EQ(paper_tables(), (std::vector<std::string>{"I", "I-learned", "II", "III"}));
}

// SET-1e4 and SET-H1: shadow on the truth-driven walk run where their weights ship, else "no weights".
void AblationRowsAreRecomputedFromTheLogs() {
  auto truth_logs = logs_of("walk", "nominal", "truth");
  for (const auto& [label, name] : std::vector<std::pair<std::string, std::string>>{{"SET-1e4", "set:walk-1e4"},
                                                                                    {"SET-H1", "set:walk-h1"}}) {
    auto shadow = rmse_of(truth_logs, name, false);
    if (shadow.ticks == 0) {
      EXPECT_NE(row("Estimation error", {label, "—"})[2].find("no weights"), std::string::npos) << label;
      continue;
    }
    auto cells = row("Estimation error", {label, name});
    for (int k = 0; k < 4; ++k) expect_printed(cells[2 + k], shadow.rmse[k]);
  }
}

// The leak check: set:jump against set:jump-nocmd on the running jump, skill window and whole episode, h.
void LeakCheckIsRecomputedFromTheLogs() {
  auto logs = logs_of("jump", "nominal", "truth");
  if (logs.empty()) return;
  auto full = rmse_of(logs, "set:jump", true), blind = rmse_of(logs, "set:jump-nocmd", true);
  auto cells = row("## Leak check", {"jump", "set:jump"});
  if (full.ticks == 0 || blind.ticks == 0) {
    EXPECT_NE((cells[2] + cells[4]).find("no weights"), std::string::npos);
    return;
  }
  expect_printed(cells[2], full.rmse[0]);
  EXPECT_EQ(cells[3], "set:jump-nocmd");
  expect_printed(cells[4], blind.rmse[0]);
  expect_printed(cells[5], rmse_of(logs, "set:jump", false).rmse[0]);
  expect_printed(cells[6], rmse_of(logs, "set:jump-nocmd", false).rmse[0]);
}

void TableTwoShadowAndWindowErrorsAreRecomputedFromTheLogs() {
  int rows_checked = 0;
  for (const auto& task : jump_tasks()) {
    auto logs = logs_of(task, "nominal", "truth");
    if (logs.empty()) {
      EXPECT_NE(row(kTable2, {task})[4].find("not available"), std::string::npos);
      continue;
    }
    for (const std::string kind : {"set", "set-tf", "mlp", "kf"})
      for (const std::string mode : {"shadow", "teacher-forced"}) {
        const std::string name = resolved(kind), key = mode == "shadow" ? name : name + "/tf";
        auto whole = rmse_of(logs, key, false), window = rmse_of(logs, key, true);
        if (whole.ticks == 0) continue;  // no teacher-forced twin for MLP and KF
        auto cells = row(kTable2, {task, name, mode});
        EXPECT_EQ(cells[3], std::to_string(logs.size()));
        EXPECT_EQ(cells[4], std::to_string(whole.ticks));
        for (int k = 0; k < 4; ++k) expect_printed(cells[5 + k], whole.rmse[k]);
        EXPECT_EQ(cells[9], std::to_string(window.ticks));
        for (int k = 0; k < 4; ++k) expect_printed(cells[10 + k], window.rmse[k]);
        ++rows_checked;
      }
  }
  EXPECT_GE(rows_checked, 3) << "at least the KF, the MLP and a SET on the running jump";
  // SET against MLP and KF on each task's trials, paired, and the counts over the tasks.
  std::map<std::string, VerdictCounts> counts;
  for (const auto& task : jump_tasks()) {
    auto logs = logs_of(task, "nominal", "truth");
    const std::string set = resolved("set");
    if (logs.empty() || per_trial(logs, set, false).empty()) continue;
    std::vector<std::string> against;
    for (const std::string& other : {resolved("mlp"), std::string("kf")})
      if (!per_trial(logs, other, false).empty()) {
        const PairedDifference d = paired_rmse_difference(per_trial(logs, set, false), per_trial(logs, other, false),
                                                          run_bootstrap(run_seed(task, "nominal", "truth")));
        for (Verdict v : d.verdict) counts[other].add(v);
        against.push_back("against " + other + ": " + verdicts_text(d, {"h", "vx", "vy", "vz"}));
      }
    const std::string line = "- " + task + ": " + join(against, "; ") + "\n";
    EXPECT_NE(suite().report.find(line), std::string::npos) << line;
  }
  if (counts.count(resolved("mlp"))) {
    const std::string totals = "SET over Table II's tasks and targets: against " + resolved("mlp") + " " +
                               verdict_counts_text(counts[resolved("mlp")]);
    EXPECT_NE(suite().report.find(totals), std::string::npos) << totals;
  }
}

void FigureFourCellsAndCountsAreRecomputedFromTheLogs() {
  const std::vector<std::string> trained = {"jump", "backflip", "sideflip", "all", "walk"};
  VerdictCounts paper, walk;
  for (const auto& applied : jump_tasks()) {
    auto logs = logs_of(applied, "nominal", "truth");
    for (const auto& t : trained) {
      auto cells = row(kFig4, {t, applied});
      auto set = rmse_of(logs, "set:" + t, false), mlp = rmse_of(logs, "mlp:" + t, false);
      if (logs.empty() || set.ticks == 0 || mlp.ticks == 0) {
        EXPECT_TRUE(cells[2].find("no weights") != std::string::npos || cells[2].find("not available") != std::string::npos)
            << cells[2];
        continue;
      }
      const PairedDifference d = paired_rmse_difference(per_trial(logs, "set:" + t, false),
                                                        per_trial(logs, "mlp:" + t, false), run_bootstrap(run_seed(applied, "nominal", "truth")));
      VerdictCounts cell;
      for (int k = 0; k < 4; ++k) {
        expect_printed(cells[2 + k], set.rmse[k]);
        expect_printed(cells[6 + k], mlp.rmse[k]);
        cell.add(d.verdict[k]);
        (t == "walk" ? walk : paper).add(d.verdict[k]);
      }
      EXPECT_EQ(cells[10], verdict_counts_text(cell));
    }
  }
  EXPECT_NE(suite().report.find("SET against MLP over the paper's 48 cells: " + verdict_counts_text(paper)),
            std::string::npos);
  EXPECT_NE(suite().report.find("Walk row: " + verdict_counts_text(walk)), std::string::npos);
}

void TableThreeSuccessRatesAndResetCountsAreRecomputedFromTheLogs() {
  for (const auto& task : jump_tasks()) {
    std::vector<std::pair<std::string, std::array<int, 2>>> rates;  // label, {successes, attempts}
    for (const auto& d : paper_drivers()) {
      const std::string name = resolved(d.kind);
      auto logs = logs_of(task, "stress", name);
      auto cells = row(kTable3, {task, d.label, name});
      if (logs.empty()) {
        EXPECT_EQ(cells[3], "—");
        continue;
      }
      int attempts = 0, successes = 0, falls = 0;
      for (const auto* l : logs) attempts += l->skill_requests, successes += l->skill_successes, falls += l->fell;
      rates.push_back({d.label, {successes, attempts}});
      EXPECT_EQ(cells[4], std::to_string(successes) + " / " + std::to_string(attempts));
      expect_printed(cells[5], static_cast<double>(successes) / attempts);
      auto ci = wilson(successes, attempts);
      char text[64];
      std::snprintf(text, sizeof text, "[%.2f, %.2f]", ci[0], ci[1]);
      EXPECT_EQ(cells[6], text);
      EXPECT_EQ(cells[7], std::to_string(falls));
    }
    for (const auto& [a, ra] : rates)  // a difference is claimed exactly when its interval excludes 0
      for (const auto& [b, rb] : rates) {
        const Interval d = newcombe_difference(ra[0], ra[1], rb[0], rb[1]);
        const std::string claim = "- " + task + ": " + a + " above " + b + " by ";
        EXPECT_EQ(suite().report.find(claim) != std::string::npos, d.lo > 0) << claim;
      }
  }
  for (const auto& d : paper_drivers()) {
    const std::string name = resolved(d.kind);
    auto logs = logs_of("reset", "stress", name);
    auto cells = row(kReset, {d.label, name});
    if (logs.empty()) continue;
    int falls = 0, stood = 0, missed = 0, false_resets = 0;
    for (const auto* l : logs) falls += l->fell, stood += l->stood_up, missed += l->missed_reset, false_resets += l->false_resets;
    EXPECT_EQ(cells[3], std::to_string(falls));
    EXPECT_EQ(cells[4], std::to_string(stood));
    if (falls > 0)
      expect_printed(cells[5], static_cast<double>(stood) / falls);
    else
      EXPECT_EQ(cells[5], "no falls");
    EXPECT_EQ(cells[6], std::to_string(missed));
    EXPECT_EQ(cells[7], std::to_string(false_resets));
  }
}

void ResultsJsonRunsAreRecomputedFromTheLogs() {
  for (const auto& run : suite().results["runs"]) {
    auto logs = logs_of(run["task"], run["condition"], run["estimator"]);
    ASSERT_EQ(static_cast<int>(logs.size()), run["trials"].get<int>());
    for (auto it = run["shadow_rmse"].begin(); it != run["shadow_rmse"].end(); ++it) {
      auto whole = rmse_of(logs, it.key(), false), window = rmse_of(logs, it.key(), true);
      int k = 0;
      for (const char* target : {"h", "vx", "vy", "vz"}) {
        EXPECT_DOUBLE_EQ(it.value()[target].get<double>(), whole.rmse[k]) << it.key() << " " << target;
        EXPECT_DOUBLE_EQ(run["window_rmse"][it.key()][target].get<double>(), window.rmse[k]);
        ++k;
      }
    }
    int falls = 0;
    for (const auto* l : logs) falls += l->fell;
    EXPECT_EQ(run["falls"].get<int>(), falls);
    auto ci = wilson(run["successes"].get<int>(), run["attempts"].get<int>());
    EXPECT_DOUBLE_EQ(run["success_ci"][0].get<double>(), ci[0]);
    EXPECT_DOUBLE_EQ(run["success_ci"][1].get<double>(), ci[1]);
    for (auto it = run["shadow_rmse_ci"].begin(); it != run["shadow_rmse_ci"].end(); ++it) {
      const auto whole = rmse_intervals(per_trial(logs, it.key(), false), run_bootstrap(run["seed"].get<uint64_t>()));
      const auto window = rmse_intervals(per_trial(logs, it.key(), true), run_bootstrap(run["seed"].get<uint64_t>()));
      int k = 0;
      for (const char* target : {"h", "vx", "vy", "vz"}) {
        EXPECT_DOUBLE_EQ(it.value()[target][0].get<double>(), whole[k].lo) << it.key() << " " << target;
        EXPECT_DOUBLE_EQ(it.value()[target][1].get<double>(), whole[k].hi);
        EXPECT_DOUBLE_EQ(run["window_rmse_ci"][it.key()][target][1].get<double>(), window[k].hi);
        EXPECT_LE(whole[k].lo, run["shadow_rmse"][it.key()][target].get<double>() + 1e-12);
        ++k;
      }
    }
    for (const char* key : {"estimator", "task", "trials", "seed", "rmse", "rmse_ci", "shadow_rmse", "shadow_rmse_ci",
                            "window_rmse", "window_rmse_ci", "diverged", "failures", "estimator_faults", "tracking_rmse",
                            "success_rate", "success_ci", "falls", "reset_success_rate", "missed_resets", "false_resets"})
      EXPECT_TRUE(run.contains(key)) << key;
  }
}

void SaysPlainlyWhatIsNotAvailable() {
  const std::string& r = suite().report;
  EXPECT_NE(r.find("## Not available, and why"), std::string::npos);
  for (const auto& p : suite().result.plan)
    if (!p.unavailable.empty()) {
      EXPECT_NE(r.find(p.unavailable), std::string::npos) << p.unavailable;
    }
}

void WritesThePngFiguresItLinks() {
  const fs::path dir = suite().dir.path / "report";
  int figures = 0;
  std::stringstream in(suite().report);
  std::string line;
  while (std::getline(in, line)) {
    auto open = line.find("](");
    if (line.rfind("![", 0) != 0 || open == std::string::npos) continue;
    const std::string name = line.substr(open + 2, line.size() - open - 3);
    std::ifstream png(dir / name, std::ios::binary);
    char magic[8] = {};
    png.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << name;
    ++figures;
  }
  EXPECT_GE(figures, 5) << "walk and jump traces and histograms, and the Fig. 4 heatmap";
}

// One test, so ctest runs the reduced suite once: each check names itself on failure.
TEST(PaperSuite, ReducedSuiteReportAndResultsAreRecomputedFromTheTrialLogs) {
  ASSERT_NO_FATAL_FAILURE(suite());
  {
    SCOPED_TRACE("StatesNAndWallTimeAndWritesTheRawLogs");
    StatesNAndWallTimeAndWritesTheRawLogs();
  }
  {
    SCOPED_TRACE("TableOneTrackingIsRecomputedFromTheLogs");
    TableOneTrackingIsRecomputedFromTheLogs();
  }
  {
    SCOPED_TRACE("TableOneEstimationErrorsAreRecomputedFromTheLogs");
    TableOneEstimationErrorsAreRecomputedFromTheLogs();
  }
  {
    SCOPED_TRACE("LearnedTableOneIsRecomputedFromTheLogs");
    LearnedTableOneIsRecomputedFromTheLogs();
  }
  {
    SCOPED_TRACE("TablesSelectTheRunsTheyName");
    TablesSelectTheRunsTheyName();
  }
  {
    SCOPED_TRACE("AblationRowsAreRecomputedFromTheLogs");
    AblationRowsAreRecomputedFromTheLogs();
  }
  {
    SCOPED_TRACE("LeakCheckIsRecomputedFromTheLogs");
    LeakCheckIsRecomputedFromTheLogs();
  }
  {
    SCOPED_TRACE("TableTwoShadowAndWindowErrorsAreRecomputedFromTheLogs");
    TableTwoShadowAndWindowErrorsAreRecomputedFromTheLogs();
  }
  {
    SCOPED_TRACE("FigureFourCellsAndCountsAreRecomputedFromTheLogs");
    FigureFourCellsAndCountsAreRecomputedFromTheLogs();
  }
  {
    SCOPED_TRACE("TableThreeSuccessRatesAndResetCountsAreRecomputedFromTheLogs");
    TableThreeSuccessRatesAndResetCountsAreRecomputedFromTheLogs();
  }
  {
    SCOPED_TRACE("ResultsJsonRunsAreRecomputedFromTheLogs");
    ResultsJsonRunsAreRecomputedFromTheLogs();
  }
  {
    SCOPED_TRACE("SaysPlainlyWhatIsNotAvailable");
    SaysPlainlyWhatIsNotAvailable();
  }
  {
    SCOPED_TRACE("WritesThePngFiguresItLinks");
    WritesThePngFiguresItLinks();
  }
}

}  // namespace
}  // namespace set
