#include "engine/live/video/overlay.h"

#include <cstdio>

namespace set::video {

void PlotHistory::add(double t, const Privileged& truth, const Privileged& estimate) {
  samples_.push_back({static_cast<float>(t), static_cast<float>(truth.h), static_cast<float>(estimate.h),
                      static_cast<float>(truth.vx), static_cast<float>(estimate.vx)});
  while (!samples_.empty() && samples_.front().t < t - window_) samples_.pop_front();
  while (samples_.size() > kMaxSamples) samples_.pop_front();
}

void overlay_text(const PanelOverlay& o, std::string& labels, std::string& values, bool compact) {
  char buf[512];
  std::string state = o.state;
  if (!o.skill.empty()) state += " (" + o.skill + ")";
  if (compact) {  // a small panel: three short lines
    std::snprintf(buf, sizeof buf, "%.2f s\n%s\nvx %.2f yaw %.2f", o.time, state.c_str(), o.command.vx,
                  o.command.yaw_rate);
    labels = o.estimator + "\n\ncmd";
    values = buf;
    return;
  }
  std::snprintf(buf, sizeof buf, "%s\n%.2f s\n%s\nvx %.2f  vy %.2f  yaw %.2f\n%.2f m", o.estimator.c_str(), o.time,
                state.c_str(), o.command.vx, o.command.vy, o.command.yaw_rate, o.command.jump_height);
  values = buf;
  labels = "driver\ntime\nstate\ncommand\njump target";
  if (o.reset_triggers > 0) {
    labels += "\nresets";
    values += "\n" + std::to_string(o.reset_triggers);
  }
  if (!o.event.empty()) {
    labels += "\nevent";
    constexpr size_t kMaxEvent = 40;  // the full text of refusals is in record's notes
    values += "\n" + (o.event.size() > kMaxEvent ? o.event.substr(0, kMaxEvent - 3) + "..." : o.event);
  }
}

}  // namespace set::video
