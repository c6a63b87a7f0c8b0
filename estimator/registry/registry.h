#pragma once
// The estimator kinds, one entry each: its name, how one is made (from a weight file, from a config
// file, or by the episode), how it trains if it trains, and what it offers. Everything that lists or
// makes estimators reads this table: the factory (engine/robot/estimator_factory.h), `train`,
// `collect --driver`, `eval`, the paper suite's rows and columns, `serve`'s list and /api/state.
//
// A new kind is one folder (its Estimator) and one registration: a line in the built-in list of
// registry.cpp, or register_estimator_kind() from outside the library (a test, a plug-in build).
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "estimator/estimator.h"
#include "estimator/train/trainer.h"

namespace set {

// Where an estimator of a kind comes from when it is made.
struct EstimatorSource {
  std::filesystem::path root;  // the project root (configs/, assets/)
  std::filesystem::path file;  // the weight or module file, for a kind made from one; empty otherwise
  std::string name;            // the name it runs under, e.g. "set:walk"
};

using MakeEstimator = std::function<std::unique_ptr<Estimator>(const EstimatorSource&)>;
using TrainEstimator =
    std::function<TrainResult(const DatasetRows& data, const TrainConfig& config, const std::string& out_path,
                              const ProgressCallback& progress, const TrainControl& control)>;

struct EstimatorKind {
  enum class Made {
    ByEpisode,    // truth and none: the episode builds them (truth reads the simulator)
    FromConfig,   // from the project's configs alone (kf: configs/estimators/kf.json); no variants
    FromWeights,  // from assets/weights/<name>-<variant>.safetensors; variants by training task
    FromFile      // from the file named after the colon (torch:MODULE.pt), or one in assets/weights/
  };
  std::string name;     // as written in --estimators: "set", "mlp", "kf", ...
  std::string summary;  // one line for --help and listings
  Made made = Made::FromConfig;
  MakeEstimator make;  // null for Made::ByEpisode
  // Training, for a kind that trains on datasets: the training config's "model" key it needs
  // (configs/training/<name>.json by default) and the function; both empty when it does not train.
  std::string trains_as;
  TrainEstimator train;
  // For a kind made from a file: the names of its files that ship in assets/weights/ (what follows
  // the colon, e.g. "gru.pt"), for listings; null when none are listed.
  std::function<std::vector<std::string>(const std::filesystem::path& root)> shipped;
  // What it offers, for listings (the objects offer the same through Estimator's interfaces).
  bool feeds_back = false;  // feeds back its own past outputs (SET): scored teacher-forced too
  bool attends = false;     // shows its attention (Estimator::attention)
  // The paper report's name for its column or row ("SET (ours)", "MLP", "KF"); empty: not a
  // column of its own (e.g. set-tf, which the report shows beside SET).
  std::string paper_label;
  // Set by register_estimator_kind: a kind added beside the built-in ones.
  bool registered = false;

  bool learned() const { return made == Made::FromWeights; }
  bool trains() const { return static_cast<bool>(train); }
};

// Every kind, the built-ins first (set, set-tf, mlp, kf, truth, none), then the registered ones
// in the order of registration.
const std::vector<EstimatorKind>& estimator_kind_table();
// The entry named `name`; null for an unknown name.
const EstimatorKind* find_estimator_kind(const std::string& name);
// Adds a kind after the built-ins. Throws std::invalid_argument for an empty or taken name, a
// name with ':' or ',', or an entry that cannot be made (no make function where one is needed).
void register_estimator_kind(EstimatorKind kind);
// The kinds that can be named without a file, as listings order them: those made by the episode
// (truth, none), then those made from configs (kf, ...), then those made from weights (set, set-tf,
// mlp, ...), each group in table order.
std::vector<std::string> listed_kind_names();
// The names of the kinds for which `keep` holds, in table order.
std::vector<std::string> estimator_kind_names(const std::function<bool(const EstimatorKind&)>& keep = nullptr);

}  // namespace set
