#pragma once
// What the overlay burned into videos shows (engine/live/video/cpu_overlay.h draws it): per panel,
// the driving estimator's estimated-vs-true trunk height h and forward velocity vx over the last
// seconds (PlotHistory), and a text block with the driver, sim time, FSM state and skill phase, the
// command and the latest request (PanelOverlay, overlay_text).
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "engine/policy/command.h"
#include "estimator/estimator.h"

namespace set::video {

// Estimator-tick samples for the plots: the last window_s seconds.
class PlotHistory {
 public:
  static constexpr size_t kMaxSamples = 1000;  // a plot's most points
  explicit PlotHistory(double window_s = 4.0) : window_(window_s) {}
  void add(double t, const Privileged& truth, const Privileged& estimate);
  void clear() { samples_.clear(); }
  double window() const { return window_; }
  struct Sample {
    float t, h_true, h_est, vx_true, vx_est;
  };
  const std::deque<Sample>& samples() const { return samples_; }

 private:
  double window_;
  std::deque<Sample> samples_;
};

struct PanelOverlay {
  std::string estimator;  // the driver's name, e.g. "set:walk"
  double time = 0;        // s, scenario time
  std::string state;      // FSM state (locomotion, skill, recover, ...)
  std::string skill;      // skill phase ("" outside a skill)
  Command command;
  std::string event;      // the latest scenario event, shown for a while after it happened
  int reset_triggers = 0;
};

// The text block of a panel, two columns (labels, values); compact: three short lines for a small
// panel.
void overlay_text(const PanelOverlay& overlay, std::string& labels, std::string& values, bool compact = false);

}  // namespace set::video
