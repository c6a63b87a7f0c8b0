#pragma once
// One subcommand per file (app/<name>.cpp), each described by its cli::Command.
#include <vector>

#include "app/cli.h"

namespace set::app {

cli::Command serve_command();
cli::Command demo_command();
cli::Command collect_command();
cli::Command train_command();
cli::Command eval_command();
cli::Command record_command();
cli::Command tune_command();
cli::Command merge_command();
cli::Command scaling_command();
cli::Command exposure_command();

// Every subcommand, in the order the overview lists them.
std::vector<cli::Command> all_commands();

}  // namespace set::app
