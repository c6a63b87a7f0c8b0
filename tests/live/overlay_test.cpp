// What the burned-in overlay shows: its text block and the window of its plots.
#include "engine/live/video/overlay.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace set::video {
namespace {

struct Scene {
  PlotHistory plots;
  PanelOverlay overlay;
  Scene() {
    for (int i = 0; i < 150; ++i) {
      Privileged truth{0.25 + 0.05 * std::sin(i * 0.1), 1.0 + 0.2 * std::cos(i * 0.07), 0, 0};
      Privileged est{truth.h + 0.01, truth.vx - 0.1, 0, 0};
      plots.add(i * 0.02, truth, est);
    }
    overlay.estimator = "kf";
    overlay.time = 3.0;
    overlay.state = "skill";
    overlay.skill = "flight";
    overlay.command.vx = 1.0;
    overlay.event = "jump to 0.35 m";
  }
};

TEST(Overlay, TextNamesDriverTimeStateCommandAndEvent) {
  Scene s;
  std::string labels, values;
  overlay_text(s.overlay, labels, values);
  for (const char* l : {"driver", "time", "state", "command", "jump target", "event"})
    EXPECT_NE(labels.find(l), std::string::npos) << l;
  for (const char* v : {"kf", "3.00 s", "skill (flight)", "vx 1.00", "jump to 0.35 m"})
    EXPECT_NE(values.find(v), std::string::npos) << v;
  s.overlay.event = std::string(80, 'x');
  overlay_text(s.overlay, labels, values);
  EXPECT_NE(values.find("..."), std::string::npos) << "long events are cut";
  overlay_text(s.overlay, labels, values, true);
  EXPECT_EQ(std::count(values.begin(), values.end(), '\n'), 2) << "compact: three lines";
}

TEST(Overlay, PlotHistoryKeepsItsWindow) {
  PlotHistory h(4.0);
  for (int i = 0; i <= 500; ++i) h.add(i * 0.02, {}, {});
  ASSERT_FALSE(h.samples().empty());
  EXPECT_NEAR(h.samples().back().t, 10.0, 1e-5);
  EXPECT_GE(h.samples().front().t, 6.0 - 1e-5);
}

}  // namespace
}  // namespace set::video
