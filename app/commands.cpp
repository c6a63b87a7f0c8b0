#include "app/commands.h"

namespace set::app {

std::vector<cli::Command> all_commands() {
  return {serve_command(), demo_command(),   collect_command(), train_command(),   eval_command(),
          merge_command(), record_command(), tune_command(),    scaling_command(), exposure_command()};
}

}  // namespace set::app
