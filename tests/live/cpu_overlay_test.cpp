// The overlay drawn on the CPU over a read-back frame: the canvas writes only where it was asked
// to, and the plots put each line's pixels where its data say.
#include "engine/live/video/cpu_overlay.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace set::video {
namespace {

// A flat grey frame, bottom row first.
std::vector<unsigned char> grey_frame(int width, int height, unsigned char level = 90) {
  return std::vector<unsigned char>(static_cast<size_t>(width) * height * 3, level);
}

struct Pixel {
  int r, g, b;
};
// (x, y) from the top-left corner, as the canvas counts, in a bottom-row-first frame.
Pixel at(const std::vector<unsigned char>& rgb, int width, int height, int x, int y) {
  const size_t i = (static_cast<size_t>(height - 1 - y) * width + x) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

bool is_truth_green(Pixel p) { return p.g > 150 && p.g > p.r + 60 && p.g > p.b + 60; }
bool is_estimate_orange(Pixel p) { return p.r > 150 && p.r > p.g + 40 && p.g > p.b + 40; }

// Any pixel of the colour within ±radius rows of row y at column x.
template <class Test>
bool near_row(const std::vector<unsigned char>& rgb, int width, int height, int x, double y, int radius, Test test) {
  for (int dy = -radius; dy <= radius; ++dy) {
    const int row = static_cast<int>(std::lround(y)) + dy;
    if (row >= 0 && row < height && test(at(rgb, width, height, x, row))) return true;
  }
  return false;
}

TEST(OverlayCanvas, DrawsOnlyInsideTheLoadedRegionsAndKeepsTheFrameBottomRowFirst) {
  const int w = 64, h = 48;
  auto rgb = grey_frame(w, h);
  OverlayCanvas canvas(w, h);
  canvas.load(rgb.data(), {0, 0, 32, 10});  // the top ten rows of the left half
  canvas.fill({0, 0, w, h}, {1, 0, 0, 1});  // red everywhere: only the loaded region takes it
  canvas.store(rgb.data());
  const Pixel inside = at(rgb, w, h, 5, 2), right = at(rgb, w, h, 40, 2), below = at(rgb, w, h, 5, 20);
  EXPECT_EQ(inside.r, 255);
  EXPECT_EQ(inside.g, 0);
  EXPECT_EQ(right.r, 90) << "outside the loaded region the frame is untouched";
  EXPECT_EQ(below.r, 90);
  // Top row of the picture is the last row of the buffer.
  EXPECT_EQ(rgb[(static_cast<size_t>(h - 1) * w) * 3], 255);
  EXPECT_EQ(rgb[0], 90);
}

TEST(OverlayCanvas, TranslucentFillBlendsWithThePicture) {
  const int w = 32, h = 32;
  auto rgb = grey_frame(w, h, 200);
  OverlayCanvas canvas(w, h);
  canvas.load(rgb.data(), {0, 0, w, h});
  canvas.fill({0, 0, w, h}, {0, 0, 0, 0.5});
  canvas.store(rgb.data());
  EXPECT_NEAR(at(rgb, w, h, 10, 10).r, 100, 2) << "half black over 200 grey";
}

TEST(OverlayCanvas, TextLeavesGlyphPixels) {
  const int w = 120, h = 40;
  auto rgb = grey_frame(w, h, 0);
  OverlayCanvas canvas(w, h);
  canvas.load(rgb.data(), {0, 0, w, h});
  const double advance = canvas.text(4, 28, "set:walk", 20, {1, 1, 1, 1});
  canvas.store(rgb.data());
  EXPECT_GT(advance, 40);
  EXPECT_NEAR(advance, canvas.text_width("set:walk", 20), 1e-6);
  int lit = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) lit += at(rgb, w, h, x, y).r > 128;
  EXPECT_GT(lit, 50) << "the glyphs are drawn";
}

struct Plots {
  PlotHistory plots;
  PanelOverlay overlay;
  // Constant lines, so each sits at one row: truth h 0.15 m, estimate 0.45 m; truth vx 1, estimate 2.
  explicit Plots(double h_true = 0.15) {
    for (int i = 0; i <= 200; ++i) plots.add(i * 0.02, {h_true, 1.0, 0, 0}, {0.45, 2.0, 0, 0});
    overlay.estimator = "set:walk";
    overlay.time = 4.0;
    overlay.state = "locomotion";
    overlay.command.vx = 1.0;
  }
  // Paints this overlay on rgb (w x h) and gives the layout it used.
  PanelLayout paint(std::vector<unsigned char>& rgb, int w, int h) const {
    CpuOverlayPainter painter(w, h);
    painter.paint(rgb, overlay, plots);
    return panel_layout(w, h, overlay, plots);
  }
};

TEST(CpuOverlay, PlotsPutTruthAndEstimatePixelsWhereTheDataSay) {
  const int w = 640, h = 480;
  Plots p;
  auto rgb = grey_frame(w, h);
  const PanelLayout l = p.paint(rgb, w, h);
  ASSERT_TRUE(l.plots);
  EXPECT_FALSE(l.compact);
  EXPECT_DOUBLE_EQ(l.h.y_lo, 0.0) << "data inside the fixed range leave it as it is";
  EXPECT_DOUBLE_EQ(l.h.y_hi, 0.6);
  EXPECT_LT(l.h.figure.x + l.h.figure.width, l.vx.figure.x) << "side by side";
  EXPECT_GT(l.h.figure.y, h / 2) << "along the bottom";
  for (const PlotAxes* a : {&l.h, &l.vx}) {
    const bool vx = a == &l.vx;
    const double y_truth = a->y_pixel(vx ? 1.0 : 0.15), y_est = a->y_pixel(vx ? 2.0 : 0.45);
    int truth_columns = 0, estimate_columns = 0, wrong = 0;
    for (int x = a->pane.x + 4; x < a->pane.x + a->pane.width - 4; ++x) {
      truth_columns += near_row(rgb, w, h, x, y_truth, 1, is_truth_green);
      estimate_columns += near_row(rgb, w, h, x, y_est, 1, is_estimate_orange);
      // Half way between the two lines there is neither.
      const Pixel mid = at(rgb, w, h, x, static_cast<int>(std::lround(0.5 * (y_truth + y_est))));
      wrong += is_truth_green(mid) || is_estimate_orange(mid);
    }
    const int columns = a->pane.width - 8;
    EXPECT_GT(truth_columns, 0.95 * columns) << (vx ? "vx" : "h") << ": truth is a solid line at its value";
    EXPECT_GT(estimate_columns, 0.3 * columns) << "the estimate, dashed, at its value";
    EXPECT_LT(estimate_columns, 0.9 * columns) << "dashed, not solid";
    EXPECT_EQ(wrong, 0);
  }
}

TEST(CpuOverlay, TheYRangeWidensToDataOutsideIt) {
  Plots p(0.9);  // truth above the fixed 0..0.6 m
  const PanelLayout l = panel_layout(640, 480, p.overlay, p.plots);
  EXPECT_GT(l.h.y_hi, 0.9);
  auto rgb = grey_frame(640, 480);
  CpuOverlayPainter painter(640, 480);
  painter.paint(rgb, p.overlay, p.plots);
  const double y = l.h.y_pixel(0.9);
  EXPECT_GT(y, l.h.pane.y);
  const int x = l.h.pane.x + l.h.pane.width / 2;
  EXPECT_TRUE(near_row(rgb, 640, 480, x, y, 1, is_truth_green)) << "the line is inside the pane";
}

TEST(CpuOverlay, TextBlockTopLeftAndNothingElseOutsideTheOverlay) {
  const int w = 640, h = 480;
  Plots p;
  auto rgb = grey_frame(w, h);
  const auto before = rgb;
  CpuOverlayPainter painter(w, h);
  painter.paint(rgb, p.overlay, p.plots);
  auto changed = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += at(rgb, w, h, x, y).r != at(before, w, h, x, y).r;
    return n;
  };
  EXPECT_GT(changed(10, 10, 120, 60), 1000) << "the text block";
  EXPECT_EQ(changed(400, 40, 620, 300), 0) << "the picture right of the text block and above the plots";
}

TEST(CpuOverlay, SmallPanelsStillShowBothPlots) {
  const int w = 320, h = 360;  // one of two side-by-side panels
  Plots p;
  auto rgb = grey_frame(w, h);
  const PanelLayout l = p.paint(rgb, w, h);
  EXPECT_TRUE(l.compact);
  ASSERT_TRUE(l.plots);
  const int x = l.vx.pane.x + l.vx.pane.width / 2;
  EXPECT_TRUE(near_row(rgb, w, h, x, l.vx.y_pixel(1.0), 1, is_truth_green));
  std::vector<unsigned char> wrong_size(10);
  EXPECT_THROW(p.paint(wrong_size, w, h), std::invalid_argument);
}

}  // namespace
}  // namespace set::video
