#pragma once
// How every MP4 renders its frames (record and "save the last 20 s"): the round geoms at 16 x 8
// (MuJoCo's default 28 x 16 costs llvmpipe more vertex work for no visible gain at video sizes),
// and (their callers) a tracking camera settled on the first pose at frame 0.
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

}  // namespace set::video
