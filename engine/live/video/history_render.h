#pragma once
// Re-rendering recorded session states (engine/live/session/state_history.h) into an MP4: one video
// frame per history entry, each rendered from its own qpos, with the overlay `record` draws
// (engine/live/video/cpu_overlay.h: estimated-vs-true h and vx plots of the driving estimator,
// state, command, the latest request). Runs on the calling thread, which gets a GL context of its
// own (its own Renderer): the live render loop and the sim are not touched.
#include <mujoco/mujoco.h>

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "engine/live/session/state_history.h"
#include "engine/live/video/mp4_writer.h"

namespace set::video {

struct HistoryRenderOptions {
  std::string camera = "track";  // engine/render camera_names()
  bool overlay = true;
  bool shadows = false;  // as record: about 2x the software-rendering cost
  std::vector<std::string> estimator_names;  // HistoryFrame::driver indexes these (the overlay's label)
  std::function<void(long done, long total)> progress;  // after each frame written
  const std::atomic<bool>* cancel = nullptr;            // set: stop and throw VideoError
};

struct HistoryRenderResult {
  long frames = 0;
  double render_seconds = 0;  // wall time, GL context and encoder flush included
};

// Renders every frame (oldest first) at the writer's size and writes it; finishes the writer.
// Throws VideoError (the writer aborted: no file) when GL or the encoder fails or it is cancelled.
HistoryRenderResult render_history(const mjModel* model, int trunk_body,
                                   const std::vector<session::HistoryFrame>& frames, Mp4Writer& writer,
                                   const HistoryRenderOptions& options);

}  // namespace set::video
