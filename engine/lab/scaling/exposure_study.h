#pragma once
// The exposure-bias table (`set-inspector exposure`): every SET variant that answers exposure bias
// differently (feedback noise std 0, 0.1, 0.3, 1.0; the unrolled training; no feedback at all;
// the purely teacher-forced set-tf) and the MLP, trained on the same episodes under the same
// budget as a scaling study's jobs (study.h), each scored on the same held-out test episodes
// teacher-forced (the truth fed back) and autoregressive (its own outputs fed back, as at a tick),
// with the gap AR − TF and its paired 95 % bootstrap interval over the test episodes. Writes
// exposure.md and exposure.csv into the output folder.
#include <filesystem>
#include <string>
#include <vector>

#include "engine/lab/scaling/study.h"

namespace set {

struct ExposureOptions {
  StudyOptions study;   // in_loop.trials is not used (the table is offline)
  int episodes = 0;     // training episodes (the first of the study's shuffle); 0: the whole pool
  std::string command;  // the command line, for the table's header
};

struct ExposureResult {
  bool finished = false;
  std::filesystem::path table, csv;
  std::vector<std::string> jobs_run;
};

// The table's methods, from the configs under root with the budget applied.
std::vector<StudyMethod> exposure_methods(const std::filesystem::path& root, const StudyBudget& budget);

ExposureResult run_exposure_study(const ExposureOptions& options);

}  // namespace set
