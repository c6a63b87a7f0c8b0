#pragma once
// 2-D drawing on the CPU over a rendered RGB frame (width × height × 3 bytes, bottom row first, as
// GL reads it back), with Cairo: filled translucent rectangles, solid and dashed polylines, text.
// Coordinates are pixels from the frame's top-left corner, y down (Cairo's convention).
//
// Only the regions load()ed are drawn on: load copies a rectangle of the frame into the canvas,
// store writes every loaded rectangle back. Drawing outside them is dropped, so a caller loads just
// the parts its overlay covers (the text block, the plots) and pays for nothing else. The canvas
// keeps its surface between frames: one per panel size, reused for every frame.
#include <memory>
#include <string>
#include <vector>

namespace set::video {

struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;  // top-left corner and size, pixels
};

struct Colour {
  double r = 1, g = 1, b = 1, a = 1;  // 0..1, not premultiplied
};

struct PlotPoint {
  double x, y;  // pixels
};

class OverlayCanvas {
 public:
  OverlayCanvas(int width, int height);  // throws std::invalid_argument outside 1..4096 pixels
  ~OverlayCanvas();
  OverlayCanvas(const OverlayCanvas&) = delete;
  OverlayCanvas& operator=(const OverlayCanvas&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  // Copies region (clipped to the frame) of rgb into the canvas and makes it drawable.
  void load(const unsigned char* rgb, PixelRect region);
  // Writes the loaded regions back into rgb (the same layout) and forgets them.
  void store(unsigned char* rgb);

  void fill(PixelRect rect, Colour colour);
  // A polyline through points, clipped to clip; dash: on/off lengths in pixels, 0 for a solid line.
  void polyline(const std::vector<PlotPoint>& points, PixelRect clip, Colour colour, double line_width,
                double dash = 0);
  void line(PlotPoint from, PlotPoint to, Colour colour, double line_width);
  // Text with its left end at x and its baseline at y; returns its advance width in pixels.
  double text(double x, double y, const std::string& text, double size, Colour colour);
  double text_width(const std::string& text, double size);

 private:
  struct Cairo;
  std::unique_ptr<Cairo> cairo_;
  int width_, height_;
  std::vector<PixelRect> loaded_;
};

}  // namespace set::video
