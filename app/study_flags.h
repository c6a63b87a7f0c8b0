#pragma once
// The flags `scaling` and `exposure` share (the data, the output folder, the draw, the budget),
// read into a StudyOptions, and the run of a study's command: the stop signals, progress lines.
#include <functional>
#include <string>
#include <vector>

#include "app/cli.h"
#include "engine/lab/scaling/study.h"

namespace set::app {

// --data, --out, --test-episodes, --seed, --steps, --patience, --min-delta, --threads, --quiet.
std::vector<cli::Flag> study_flags();
// Throws cli::UsageError for a missing or bad flag.
StudyOptions study_options(const cli::Args& args);
// "set-inspector NAME --flag value ..." as given, for the table's header.
std::string command_line(const std::string& name, const cli::Args& args, const std::vector<cli::Flag>& flags);
// Runs a study (`run` returns whether it finished) with SIGINT and SIGTERM stopping it between
// steps, its std::invalid_argument as a cli::UsageError. False, after saying where the finished
// jobs are kept, when it stopped: the command then exits 130.
bool run_study(StudyOptions& study, const std::function<bool()>& run);

}  // namespace set::app
