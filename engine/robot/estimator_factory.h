#pragma once
// Estimators by name, over the kinds of estimator/registry/registry.h:
//   truth, none           built by the Episode (truth needs the simulator)
//   kf                    the Kalman filter, configs/estimators/kf.json; no weights, no variants
//   set, set-tf, mlp      learned; variants by training task: set:walk, mlp:all, set-tf:jump, ...
//                         weights in assets/weights/<kind>-<task>.safetensors
// and any kind registered after them, made the same way as its entry says.
// A bare learned name means its ":all" variant; when that file is missing the best available
// variant (walk, then jump, backflip, sideflip) is used instead, with a note saying so. An
// explicit variant whose file is missing, or any bad weight file, is an error naming the file.
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimator/estimator.h"

namespace set {

class Episode;

struct EstimatorError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct EstimatorName {
  std::string kind;   // a registered kind: set | set-tf | mlp | kf | truth | none | ...
  std::string task;   // walk | jump | backflip | sideflip | all; a file kind's file; "" for kf, truth, none
  bool bare = false;  // a learned kind given without ":task" (task is then "all")
  std::string text() const { return task.empty() ? kind : kind + ":" + task; }
};

// Throws EstimatorError for an unknown kind or task, or a variant on kf / truth / none.
EstimatorName parse_estimator_name(const std::string& name);
bool is_builtin_estimator(const std::string& name);  // made by the episode: truth | none
bool is_learned_kind(const std::string& kind);       // made from weight files: set | set-tf | mlp | ...
bool is_file_kind(const std::string& kind);          // made from the file after the colon: torch:MODULE.pt
std::vector<std::string> estimator_kinds();          // every kind, in the registry's order
const std::vector<std::string>& weight_tasks();      // walk, jump, backflip, sideflip, all
// The ablations' variants (the paper's Table I and our leak check): walk-1e4 (a tenth of the walk
// data), walk-h1 (context H = 1), jump-nocmd (trained without o's cmd inputs). Named like a task:
// set:walk-h1 is assets/weights/set-walk-h1.safetensors.
const std::vector<std::string>& ablation_variants();
// Estimators of a learned walking policy, trained on its own rollouts (collect --policy NAME) and
// named by it: set:rl-walk is assets/weights/set-rl-walk.safetensors.
const std::vector<std::string>& policy_variants();
// weight_tasks(), ablation_variants(), then policy_variants(): every variant a learned kind may name.
const std::vector<std::string>& weight_variants();
// A bare learned kind means its `all` variant, else its first task variant whose weight file
// exists (walk, jump, backflip, sideflip); kept bare when none does. Other names come back as given.
// Throws EstimatorError for an unknown name.
std::string resolve_estimator_name(const std::string& name, const std::filesystem::path& root);

// The index of `name` among the loaded names, -1 when none matches: the name itself, else a bare
// learned kind finds its ":all" variant ("set" finds "set:all") and an ":all" variant its bare
// kind. The one alias rule for the live session, scenarios and the HTTP API.
int index_of_estimator(const std::vector<std::string>& loaded, const std::string& name);

// root/assets/weights/<kind>-<task>.safetensors
std::filesystem::path weight_file(const std::filesystem::path& root, const std::string& kind, const std::string& task);

// Every name that can be made now: truth, none, kf, then each learned variant whose weight file
// exists (the file is not opened: a corrupt one still shows up, and fails when made).
std::vector<std::string> available_estimators(const std::filesystem::path& root);

struct MadeEstimator {
  std::unique_ptr<Estimator> estimator;
  std::string name;              // what it resolved to, e.g. "set:walk" (also estimator->name())
  std::filesystem::path file;    // its weight file; empty for kf
  std::vector<std::string> notes;  // fallbacks taken, a policy config the weights were not trained on
};

// Makes an estimator of any kind but truth and none (see add_estimators). Throws EstimatorError
// naming the file and listing what is available.
MadeEstimator make_estimator(const std::string& name, const std::filesystem::path& root);

// Adds each named estimator to the episode in order: truth and none through
// Episode::add_builtin_estimator, the others through make_estimator. Notes go to `notes` when
// given. Throws EstimatorError (nothing is added for a list with a bad name).
void add_estimators(Episode& episode, const std::vector<std::string>& names, const std::filesystem::path& root,
                    std::vector<std::string>* notes = nullptr);

}  // namespace set
