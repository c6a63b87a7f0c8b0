// The burned-in overlay: painted in place over a Renderer's frame (the fast path), or composed in a
// second GL context (the fallback); both give the same picture and leave the renderer untouched.
#include "engine/live/video/overlay.h"

#include "common/paths.h"
#include "engine/live/render/renderer.h"
#include "engine/robot/sim.h"
#include "tests/live/video_support.h"

namespace set::video {
namespace {

using namespace set::video::test;

struct Scene {
  Sim sim{load_engine_config(project_root())};
  PlotHistory plots;
  PanelOverlay overlay;
  Scene() {
    sim.reset(1);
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

// Mean absolute difference over a rectangle of two bottom-row-first frames.
double region_difference(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b, int width, int x0,
                         int y0, int x1, int y1) {
  double sum = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < 3; ++c) sum += std::abs(int(a[(y * width + x) * 3 + c]) - int(b[(y * width + x) * 3 + c]));
  return sum / ((x1 - x0) * (y1 - y0) * 3.0);
}

TEST(Overlay, PaintsInPlaceWithoutDisturbingTheRenderer) {
  Scene s;
  render::RenderOptions ro;
  ro.width = 640, ro.height = 480, ro.shadows = false;
  render::Renderer renderer(s.sim.model(), s.sim.index().trunk_body, ro);
  OverlayPainter painter(s.sim.model(), 640, 480);
  renderer.render(s.sim.data()->qpos, "fixed");
  const std::vector<unsigned char> before = renderer.rgb();
  int lo = 255, hi = 0;
  for (size_t i = 0; i < before.size(); i += 101) lo = std::min<int>(lo, before[i]), hi = std::max<int>(hi, before[i]);
  EXPECT_GT(hi - lo, 40) << "the first frame after the painter was made is a real picture";
  std::vector<unsigned char> painted;
  ASSERT_TRUE(painter.paint(renderer.rgb(), s.overlay, s.plots, painted)) << "the in-place path is the one used";
  ASSERT_EQ(painted.size(), before.size());
  // The plots (bottom 30 %) and the text block (top left) changed; the middle right did not.
  EXPECT_GT(region_difference(before, painted, 640, 20, 20, 300, 130), 5.0);
  EXPECT_GT(region_difference(before, painted, 640, 20, 400, 250, 460), 5.0);
  EXPECT_LT(region_difference(before, painted, 640, 400, 160, 620, 300), 0.01);
  // The renderer's next frame is the same as before the overlay: no GL state leaks into it
  // (llvmpipe may round a handful of pixels differently from one frame to the next).
  renderer.render(s.sim.data()->qpos, "fixed");
  EXPECT_GE(psnr(renderer.rgb(), before), 60.0);
  ASSERT_TRUE(painter.paint(renderer.rgb(), s.overlay, s.plots, painted));

  // The fallback (a second GL context, the picture drawn in, the overlay over it) looks the same.
  GlContextRef renderer_context = GlContextRef::current();
  FrameCompositor compositor(s.sim.model(), 640, 480);
  compositor.begin();
  compositor.draw_image(before.data(), 640, 480, 0, 0);
  compositor.draw_overlay(s.overlay, s.plots, mjrRect{0, 0, 640, 480});
  const std::vector<unsigned char> composed = compositor.end();
  EXPECT_GE(psnr(composed, painted), 35.0);
  renderer_context.make_current();
  renderer.render(s.sim.data()->qpos, "fixed");
  EXPECT_GE(psnr(renderer.rgb(), before), 60.0) << "the compositor's context leaves the renderer's alone";
}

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
