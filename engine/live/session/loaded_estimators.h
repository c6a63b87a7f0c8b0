#pragma once
// The estimators a live session runs, by name: those it built (in the episode's order, each timed,
// engine/robot/estimator_timing.h), those it could not build, and those that report attention.
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/robot/episode.h"
#include "engine/robot/estimator_timing.h"

namespace set::session {

class LoadedEstimators {
 public:
  // Builds an estimator that is not built in (set, mlp, kf, ...): nullptr if it has none (no weights).
  using Factory = std::function<std::unique_ptr<Estimator>(const std::string& name, const Episode& episode)>;
  // An attending estimator: its index and the estimator (its attention() is never null).
  using Attending = std::pair<int, const Estimator*>;

  // Builds each named estimator ("truth" and "none" by the episode, the others by factory) and
  // adds it to the episode; names that cannot be built are skipped and listed in missing().
  // Throws std::invalid_argument when none could be built.
  LoadedEstimators(Episode& episode, const std::vector<std::string>& names, const Factory& factory);

  const std::vector<std::string>& names() const { return names_; }
  const std::vector<std::string>& missing() const { return missing_; }
  const std::string& name(int index) const { return names_[static_cast<size_t>(index)]; }
  int index(const std::string& name) const;  // as index_of_estimator: "set" finds "set:all"; -1: none
  // The loaded name name stands for ("set" -> "set:all"); throws Unavailable for a known kind that
  // is not loaded, std::invalid_argument for an unknown name.
  const std::string& check(const std::string& name) const;

  const std::vector<Attending>& attending() const { return attending_; }
  // The one whose attention the dashboard watches: the driver if it attends, else the first that
  // does; null when none does.
  const Attending* watched(int driver) const;
  size_t widest_attention() const;  // the most attention weights any of them reports
  // Each one's latest update() time, µs, in the episode's order.
  std::vector<double> latency_us() const { return timing_.latest_us(); }

 private:
  std::vector<std::string> names_, missing_;
  EstimatorTiming timing_;
  std::vector<Attending> attending_;
};

}  // namespace set::session
