#pragma once
// The data-scaling study (`set-inspector scaling`): SET and the MLP trained on nested subsets of
// truth-driven data of each size, under one budget rule, each scored on the same held-out test
// episodes in shadow (autoregressive, whole episode and skill rows) and in the loop on eval's
// scenarios, with paired bootstrap intervals of SET − MLP per size; the table (scaling.md,
// scaling.csv) and the figure (scaling.png) go into the study's output folder
// (docs/estimators.md, "The scaling study").
#include <filesystem>
#include <string>
#include <vector>

#include "engine/lab/scaling/study.h"

namespace set {

struct ScalingOptions {
  StudyOptions study;
  std::vector<int> sizes;            // training episodes, ascending, at least one
  std::filesystem::path set_config;  // default root/configs/training/set.json
  std::filesystem::path mlp_config;  // default root/configs/training/mlp.json
  std::string command;               // the command line, for the table's header
};

struct ScalingResult {
  bool finished = false;  // false: stopped; the re-run continues where it stopped
  std::filesystem::path table, csv, figure;
  std::vector<std::string> jobs_run;  // trained or scored in this run
};

// The methods of the study: set and mlp from their configs with the budget applied.
std::vector<StudyMethod> scaling_methods(const ScalingOptions& options);

// Throws std::invalid_argument (sizes not ascending, above the pool, bad data or settings) before
// any job runs.
ScalingResult run_scaling_study(const ScalingOptions& options);

}  // namespace set
