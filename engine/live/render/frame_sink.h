#pragma once
// Something that wants every frame the live render loop renders (a live recording). The render
// thread calls it right after each frame is read back; it must copy what it keeps and not block.
#include <string>

namespace set::render {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // While true the render loop renders at its full rate even when nobody watches the stream.
  virtual bool wants_frames() const = 0;
  // rgb: width × height × 3 bytes, bottom row first (Renderer::rgb()); sim_time: the episode
  // time (s) of the pose it shows.
  virtual void take(const unsigned char* rgb, int width, int height, double sim_time) = 0;
};

}  // namespace set::render
