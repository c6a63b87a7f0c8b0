#pragma once
// How every MP4 renders its frames (record and "save the last 20 s"): the round geoms at 16 x 8
// (MuJoCo's default 28 x 16 costs llvmpipe more vertex work for no visible gain at video sizes),
// and a tracking camera settled on the first pose before frame 0.
#include "engine/live/render/renderer.h"

namespace set::video {

inline render::RenderOptions video_render_options(int width, int height, bool shadows) {
  render::RenderOptions ro;
  ro.width = width;
  ro.height = height;
  ro.shadows = shadows;
  ro.numslices = 16;
  ro.numstacks = 8;
  return ro;
}

// Renders of the first pose (not read back) so that MuJoCo's tracking-camera smoothing, which
// moves the look-at a fifth of the way per render, has settled at frame 0.
constexpr int kCameraWarmupRenders = 20;

// Before frame 0: the warm-up renders of its pose (none for the fixed camera, which does not move).
inline void settle_camera(render::Renderer& renderer, const double* qpos, const std::string& camera) {
  if (camera == "fixed") return;
  for (int w = 0; w < kCameraWarmupRenders; ++w) renderer.render(qpos, camera, "", false);
}

}  // namespace set::video
