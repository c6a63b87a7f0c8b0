#pragma once
// report.md of eval --suite paper: Tables I–III, Fig. 4, the leak check, what is not available and
// why, and the figures. Every number comes from the runs (and so from trials.jsonl):
// tests/lab recomputes each one from the logs.
#include <string>
#include <vector>

#include "engine/lab/evaluation/paper_plan.h"
#include "engine/lab/evaluation/trial_rules.h"

namespace set {

std::string paper_report(const PaperSuiteResult& result, const PaperConfig& paper, const TrialRules& rules,
                         const PaperPlan& plan, const CrossTransfer& cross, const std::vector<std::string>& figures);

// Number formats of the report (the test reads them back): h in m to 0.1 mm, velocities to 1 mm/s.
std::string format_h(double metres);
std::string format_v(double metres_per_second);
// "better in 14, worse in 3, no difference in 31 of 48".
std::string verdict_counts_text(const VerdictCounts& counts);
// Each target's verdict of a paired difference, e.g. "vx worse · vy no difference · yaw worse"
// (the first targets.size() of the four).
std::string verdicts_text(const PairedDifference& d, const std::vector<std::string>& targets);
// Each trial's tracking errors (vx, vy, yaw rate; the fourth target 0) of one run, in trial order:
// the unit of the paired comparison of two drivers on the same trials.
std::vector<SquaredErrors> tracking_per_trial(const std::vector<TrialLog>& logs, const std::string& task,
                                              const std::string& condition, const std::string& driver);

}  // namespace set
