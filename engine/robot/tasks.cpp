#include "engine/robot/tasks.h"

#include <algorithm>

#include "engine/policy/skill_table.h"

namespace set {

std::vector<CollectTask> collect_tasks() {
  std::vector<CollectTask> tasks = {{"walk", Skill::None}};
  for (Skill skill : all_skills()) tasks.push_back({skill_name(skill), skill});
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

Skill task_skill(const std::string& task) {
  for (const auto& t : collect_tasks())
    if (t.name == task) return t.skill;
  throw std::invalid_argument("unknown task '" + task + "' (" + join(task_names()) + ")");
}

TaskSelection select_tasks(const std::string& task, const SkillAvailable& available) {
  if (!is_task_name(task)) throw std::invalid_argument("unknown task '" + task + "' (" + join(task_names()) + ")");
  TaskSelection selection;
  std::vector<std::string> missing;
  for (const auto& t : collect_tasks()) {
    if (task != "all" && t.name != task) continue;
    if (t.skill == Skill::None || available(t.skill)) {
      selection.tasks.push_back(t.name);
    } else if (task != "all") {
      throw TaskUnavailable("task '" + t.name + "': the policy has no " + t.name + " skill (configs/skills/" + t.name +
                            ".json is missing)");
    } else {
      missing.push_back(t.name);
    }
  }
  if (!missing.empty())
    selection.note = "task 'all' covers " + join(selection.tasks) + " only: " + join(missing) +
                     " left out (the policy has no such skill: configs/skills/NAME.json is missing)";
  return selection;
}

}  // namespace set
