#include "engine/collect/tasks.h"

#include <algorithm>
#include <stdexcept>

namespace set {

const std::vector<CollectTask>& collect_tasks() {
  static const std::vector<CollectTask> tasks = {
      {"walk", true, ""},
      {"jump", false, "Policy II skills, not built yet"},
      {"backflip", false, "Policy II skills, not built yet"},
      {"sideflip", false, "Policy II skills, not built yet"},
  };
  return tasks;
}

std::vector<std::string> task_names() {
  std::vector<std::string> names;
  for (const auto& t : collect_tasks()) names.push_back(t.name);
  names.push_back("all");
  return names;
}

bool is_task_name(const std::string& name) {
  const auto names = task_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

TaskSelection select_tasks(const std::string& task) {
  if (!is_task_name(task)) throw std::invalid_argument("unknown task '" + task + "' (" + join(task_names()) + ")");
  TaskSelection selection;
  std::vector<std::string> missing;
  for (const auto& t : collect_tasks()) {
    if (task != "all" && t.name != task) continue;
    if (t.available) {
      selection.tasks.push_back(t.name);
    } else if (task != "all") {
      throw TaskUnavailable("task '" + t.name + "' needs " + t.needs);
    } else {
      missing.push_back(t.name);
    }
  }
  if (!missing.empty())
    selection.note = "task 'all' covers " + join(selection.tasks) + " only: " + join(missing) +
                     " need Policy II skills, not built yet";
  return selection;
}

}  // namespace set
