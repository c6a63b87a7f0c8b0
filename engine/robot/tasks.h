#pragma once
// The tasks a dataset or a weight variant is named after: walk, one task per skill of the skill
// table (jump, backflip, sideflip, named as the skill), and all (every available task, mixed). A
// task is available when the policy has the skill its episodes need (Policy::skill_available):
// walking always, a skill's task where the policy has that skill.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/text.h"
#include "engine/policy/skill.h"

namespace set {

struct CollectTask {
  std::string name;
  Skill skill = Skill::None;  // the skill its episodes request (None: walking only)
};

// Every single task (not "all"): walk, then the skills in the table's order (jump, backflip, sideflip).
std::vector<CollectTask> collect_tasks();
// The names accepted by --task: the single tasks and "all".
std::vector<std::string> task_names();
bool is_task_name(const std::string& name);
Skill task_skill(const std::string& task);  // throws std::invalid_argument for an unknown task

struct TaskUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct TaskSelection {
  std::vector<std::string> tasks;  // the episodes cycle through these, in order
  std::string note;                // what "all" leaves out, "" when nothing
};
using SkillAvailable = std::function<bool(Skill)>;
// Throws std::invalid_argument for an unknown task (listing the names) and TaskUnavailable for a
// single task whose skill the policy lacks ("task 'sideflip': the policy has no sideflip skill
// (configs/skills/sideflip.json is missing)"). "all" selects the available tasks and notes the others.
TaskSelection select_tasks(const std::string& task, const SkillAvailable& available);

}  // namespace set
