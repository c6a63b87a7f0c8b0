#pragma once
// The render thread of a live session: owns the Renderer (and so the GL context), renders the
// session's latest pose at up to max_fps while someone watches, encodes each frame to JPEG once
// and publishes it to the session's frame slot for every MJPEG viewer.
#include <atomic>
#include <mutex>
#include <string>
#include <thread>

#include "engine/live/render/frame_sink.h"
#include "engine/live/render/frame_slot.h"
#include "engine/live/render/renderer.h"
#include "engine/live/session/session.h"

namespace set::render {

struct RenderLoopStats {
  double fps = 0;        // frames published per second, last second
  double render_ms = 0;  // mean of the last frames: scene + readback
  double jpeg_ms = 0;    // mean of the last frames: encode
  uint64_t frames = 0;
};

class RenderLoop {
 public:
  RenderLoop(session::Session& session, RenderOptions options = {}, double max_fps = 30);
  ~RenderLoop();
  RenderLoop(const RenderLoop&) = delete;
  RenderLoop& operator=(const RenderLoop&) = delete;

  void start();
  void stop();
  // Frames are rendered at max_fps while viewers > 0; otherwise one frame a second while the pose moves.
  void add_viewer() { ++viewers_; }
  void remove_viewer() { --viewers_; }
  int viewers() const { return viewers_; }
  // Every rendered frame also goes to sink (nullptr: none); returns once the previous sink is no
  // longer in use, so it may be destroyed after set_sink(nullptr).
  void set_sink(FrameSink* sink);
  // False (and nothing changes) if name is not one of camera_names().
  bool set_camera(const std::string& name);
  std::string camera() const;
  // After start(): true once the renderer is up; failure() says why it is not (then no frames come).
  bool ready() const { return ready_; }
  std::string failure() const;
  RenderLoopStats stats() const;
  const RenderOptions& options() const { return options_; }
  // The latest JPEG frame, for every MJPEG viewer (published by the render thread).
  FrameSlot& frames() { return frames_; }
  const FrameSlot& frames() const { return frames_; }

 private:
  void run();

  session::Session& session_;
  RenderOptions options_;
  double max_fps_;
  std::atomic<int> viewers_{0};
  std::atomic<bool> stopping_{false}, ready_{false};
  std::mutex sink_mutex_;  // held while the render thread hands a frame to sink_
  FrameSink* sink_ = nullptr;
  mutable std::mutex mutex_;  // camera_, failure_, stats_
  std::string camera_ = "track", failure_;
  RenderLoopStats stats_;
  FrameSlot frames_;
  std::thread thread_;
};

}  // namespace set::render
