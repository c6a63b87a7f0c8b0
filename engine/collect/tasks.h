#pragma once
// The tasks a dataset or a weight variant is named after (DESIGN.md "Estimator names"): walk,
// jump, backflip, sideflip, and all (every available task, mixed). A task is available once the
// policy has the skills its episodes need: today walking only (Policy I); the jump skills come
// with Policy II.
#include <stdexcept>
#include <string>
#include <vector>

namespace set {

struct CollectTask {
  std::string name;
  bool available = false;
  std::string needs;  // why it is unavailable ("" when available)
};

// Every single task (not "all"), in the order walk, jump, backflip, sideflip.
const std::vector<CollectTask>& collect_tasks();
// The names accepted by --task: the single tasks and "all".
std::vector<std::string> task_names();
bool is_task_name(const std::string& name);

struct TaskSelection {
  std::vector<std::string> tasks;  // the episodes cycle through these, in order
  std::string note;                // what "all" leaves out, "" when nothing
};
// Throws std::invalid_argument for an unknown task (listing the names) and TaskUnavailable for a
// single task the policy cannot run yet. "all" selects the available tasks and notes the others.
struct TaskUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};
TaskSelection select_tasks(const std::string& task);

std::string join(const std::vector<std::string>& items, const std::string& separator = ", ");

}  // namespace set
