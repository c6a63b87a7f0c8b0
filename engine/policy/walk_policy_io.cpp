#include "engine/policy/walk_policy_io.h"

#include <algorithm>
#include <cmath>

#include "common/config_reader.h"
#include "common/config_writer.h"
#include "common/text.h"

namespace set {

namespace {

// Each observation set with its name in configs and files, in the order the names are listed.
struct NamedWalkObservations {
  WalkObservations set;
  const char* name;
};
constexpr NamedWalkObservations kWalkObservationSets[] = {{WalkObservations::GroundTrue, "ground_true"},
                                                          {WalkObservations::Blind, "blind"},
                                                          {WalkObservations::Implicit, "implicit"}};

}  // namespace

std::string walk_observations_name(WalkObservations set) {
  for (const auto& s : kWalkObservationSets)
    if (s.set == set) return s.name;
  return "?";
}

const std::vector<std::string>& walk_observation_names() {
  static const std::vector<std::string> names = names_of(kWalkObservationSets);
  return names;
}

std::optional<WalkObservations> walk_observations_from_name(const std::string& name) {
  for (const auto& s : kWalkObservationSets)
    if (name == s.name) return s.set;
  return std::nullopt;
}

int WalkPolicyIo::input_dim() const {
  int dim = kObsDim;
  if (observations == WalkObservations::GroundTrue) dim += kPrivDim;
  if (observations == WalkObservations::Implicit) dim = history * kObsDim;
  return dim + (last_action ? kNumJoints : 0);
}

namespace {

// The keys after "observations", in the file's order, with their ranges.
template <typename Io, typename Visit>
void walk_policy_io_fields(Io& io, const Visit& visit) {
  visit("history", io.history, 1, 200);
  visit("last_action", io.last_action);
  visit("action_scale", io.action_scale, 1e-4, 10.0);
  visit("action_clip", io.action_clip, 1e-3, 1e3);
  visit("kp", io.kp, 0.0, 1000.0);
  visit("kd", io.kd, 0.0, 100.0);
}

}  // namespace

WalkPolicyIo read_walk_policy_io(ConfigReader& r) {
  WalkPolicyIo io;
  io.observations = *walk_observations_from_name(r.string("observations", walk_observation_names()));
  walk_policy_io_fields(io, ReadFields{r});
  return io;
}

void write_walk_policy_io(const WalkPolicyIo& io, nlohmann::json& out) {
  out["observations"] = walk_observations_name(io.observations);
  walk_policy_io_fields(io, WriteFields<nlohmann::json>{out});
}

void WalkPolicyInput::reset() {
  last_action_.fill(0);
  history_.clear();
}

void WalkPolicyInput::write(const Observation& observation, const std::array<double, 3>& command,
                            const Privileged& privileged, std::span<float> out) {
  Observation o = observation;
  o.values[Observation::kCmd + 0] = command[0];
  o.values[Observation::kCmd + 1] = command[1];
  o.values[Observation::kCmd + 2] = command[2];
  o.values[Observation::kCmd + 3] = 0;  // target jump height
  o.values[Observation::kCmd + 4] = 0;  // jump signal
  size_t at = 0;
  if (io_.observations == WalkObservations::Implicit) {
    std::array<float, kObsDim> row;
    for (int i = 0; i < kObsDim; ++i) row[i] = static_cast<float>(o.values[i]);
    if (history_.empty())
      history_.assign(io_.history, row);
    else
      history_.push_back(row);
    while (static_cast<int>(history_.size()) > io_.history) history_.pop_front();
    for (const auto& r : history_)
      for (float v : r) out[at++] = v;
  } else {
    for (int i = 0; i < kObsDim; ++i) out[at++] = static_cast<float>(o.values[i]);
    if (io_.observations == WalkObservations::GroundTrue)
      for (double v : privileged.as_array()) out[at++] = static_cast<float>(v);
  }
  if (io_.last_action)
    for (double a : last_action_) out[at++] = static_cast<float>(a);
}

JointTargets WalkPolicyInput::targets(std::span<const float> action, const std::array<double, kNumJoints>& stand) {
  JointTargets t;
  for (int k = 0; k < kNumJoints; ++k) {
    double a = static_cast<double>(action[k]);
    if (!std::isfinite(a)) a = 0;
    last_action_[k] = std::clamp(a, -io_.action_clip, io_.action_clip);
    t.q[k] = stand[k] + io_.action_scale * last_action_[k];
    t.kp[k] = io_.kp[k % 3];
    t.kd[k] = io_.kd[k % 3];
  }
  return t;
}

void WalkPolicyInput::restore(const std::array<double, kNumJoints>& last_action,
                              std::deque<std::array<float, kObsDim>> history) {
  last_action_ = last_action;
  history_ = std::move(history);
}

}  // namespace set
