#include "engine/lab/scaling/weight_file_estimator.h"

#include <mutex>
#include <stdexcept>

#include "estimator/registry/registry.h"

namespace set {

std::string weight_file_estimator(const std::string& kind, const std::filesystem::path& file) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  const EstimatorKind* base = find_estimator_kind(kind);
  if (!base || !base->learned())
    throw std::invalid_argument("weight_file_estimator: '" + kind + "' is not an estimator made from weights");
  const std::string name = "weights-" + kind;
  if (!find_estimator_kind(name)) {
    EstimatorKind k;
    k.name = name;
    k.summary = base->summary + ", from a weight file at any path";
    k.made = EstimatorKind::Made::FromFile;
    k.make = base->make;
    k.feeds_back = base->feeds_back;
    k.attends = base->attends;
    register_estimator_kind(k);
  }
  return name + ":" + std::filesystem::absolute(file).lexically_normal().string();
}

}  // namespace set
