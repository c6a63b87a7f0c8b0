#include "estimator/registry/registry.h"

#include <stdexcept>

#include "estimator/kf/kalman_filter.h"
#include "estimator/mlp/mlp_inference.h"
#include "estimator/set/set_inference.h"
#include "estimator/train/train_mlp.h"
#include "estimator/train/train_set.h"

namespace set {

namespace {

// One entry: the name, its summary and how it is made; the rest is set by the caller.
EstimatorKind kind(const std::string& name, const std::string& summary, EstimatorKind::Made made,
                   MakeEstimator make = nullptr) {
  EstimatorKind k;
  k.name = name;
  k.summary = summary;
  k.made = made;
  k.make = std::move(make);
  return k;
}

std::vector<EstimatorKind> builtin_kinds() {
  using Made = EstimatorKind::Made;
  auto set_from = [](const EstimatorSource& s) -> std::unique_ptr<Estimator> {
    return SetEstimator::load(s.file, s.name);
  };
  EstimatorKind set = kind("set", "the State Estimation Transformer, trained with feedback noise on its fed-back o'",
                           Made::FromWeights, set_from);
  set.trains_as = "set", set.train = train_set, set.feeds_back = true, set.attends = true,
  set.paper_label = "SET (ours)";
  EstimatorKind set_tf = set;
  set_tf.name = "set-tf", set_tf.summary = "SET trained purely teacher-forced (the paper's recipe)",
  set_tf.paper_label = "";
  EstimatorKind mlp =
      kind("mlp", "an MLP over a short history of o", Made::FromWeights,
           [](const EstimatorSource& s) -> std::unique_ptr<Estimator> { return MlpEstimator::load(s.file, s.name); });
  mlp.trains_as = "mlp", mlp.train = train_mlp, mlp.paper_label = "MLP";
  EstimatorKind kf = kind("kf", "a linear Kalman filter on the IMU and leg kinematics (configs/estimators/kf.json)",
                          Made::FromConfig, [](const EstimatorSource& s) -> std::unique_ptr<Estimator> {
                            return std::make_unique<KalmanFilterEstimator>(
                                KfConfig::read(s.root / "configs" / "estimators" / "kf.json"), s.name);
                          });
  kf.paper_label = "KF";
  EstimatorKind truth = kind("truth", "the simulator's truth (the only estimator that reads it)", Made::ByEpisode);
  truth.paper_label = "Ground-true";
  EstimatorKind none = kind("none", "no estimate: h = h*_walk, v = the commanded velocity", Made::ByEpisode);
  none.paper_label = "w/o Estimator";
  return {set, set_tf, mlp, kf, truth, none};
}

std::vector<EstimatorKind>& table() {
  static std::vector<EstimatorKind> kinds = builtin_kinds();
  return kinds;
}

}  // namespace

const std::vector<EstimatorKind>& estimator_kind_table() { return table(); }

const EstimatorKind* find_estimator_kind(const std::string& name) {
  for (const auto& k : table())
    if (k.name == name) return &k;
  return nullptr;
}

void register_estimator_kind(EstimatorKind kind) {
  if (kind.name.empty() || kind.name.find_first_of(":,/ ") != std::string::npos)
    throw std::invalid_argument("estimator kind '" + kind.name +
                                "': a name is non-empty, without ':', ',', '/' or spaces");
  if (find_estimator_kind(kind.name))
    throw std::invalid_argument("estimator kind '" + kind.name + "' is already registered");
  if (kind.made != EstimatorKind::Made::ByEpisode && !kind.make)
    throw std::invalid_argument("estimator kind '" + kind.name + "' has no make function");
  if (kind.made == EstimatorKind::Made::ByEpisode)
    throw std::invalid_argument("estimator kind '" + kind.name + "': only truth and none are made by the episode");
  if (kind.trains() != !kind.trains_as.empty())
    throw std::invalid_argument("estimator kind '" + kind.name + "': a kind that trains names its training model");
  kind.registered = true;
  table().push_back(std::move(kind));
}

std::vector<std::string> listed_kind_names() {
  using Made = EstimatorKind::Made;
  std::vector<std::string> names;
  for (Made made : {Made::ByEpisode, Made::FromConfig, Made::FromWeights})
    for (const auto& k : table())
      if (k.made == made) names.push_back(k.name);
  return names;
}

std::vector<std::string> estimator_kind_names(const std::function<bool(const EstimatorKind&)>& keep) {
  std::vector<std::string> names;
  for (const auto& k : table())
    if (!keep || keep(k)) names.push_back(k.name);
  return names;
}

}  // namespace set
