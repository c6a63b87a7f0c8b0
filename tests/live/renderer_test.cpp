// The off-screen renderer: OSMesa context on this thread, a real picture of the robot, JPEG out.
#include "engine/live/render/renderer.h"

#include <gtest/gtest.h>

#include "common/paths.h"
#include "engine/robot/sim.h"

namespace set::render {
namespace {

TEST(Renderer, RendersTheStandingRobotIntoANonUniformImageAndEncodesJpeg) {
  Sim sim(load_engine_config(project_root()));
  sim.reset(1);
  Renderer r(sim.model(), sim.index().trunk_body);
  ASSERT_EQ(r.width(), 640);
  ASSERT_EQ(r.height(), 480);
  for (const auto& camera : camera_names()) {
    r.render(sim.data()->qpos, camera, "t 0.00 s");
    const auto& rgb = r.rgb();
    ASSERT_EQ(rgb.size(), 640u * 480u * 3u);
    int lo = 255, hi = 0;
    for (size_t i = 0; i < rgb.size(); i += 97) lo = std::min<int>(lo, rgb[i]), hi = std::max<int>(hi, rgb[i]);
    EXPECT_GT(hi - lo, 40) << camera << ": the picture is flat";
    auto jpeg = r.encode_jpeg();
    ASSERT_GT(jpeg.size(), 1000u);
    EXPECT_EQ(jpeg[0], 0xFF);
    EXPECT_EQ(jpeg[1], 0xD8);  // JPEG start-of-image
    EXPECT_EQ(jpeg[jpeg.size() - 2], 0xFF);
    EXPECT_EQ(jpeg[jpeg.size() - 1], 0xD9);  // end-of-image
  }
  EXPECT_FALSE(r.gl_renderer().empty()) << "the GL renderer names itself (serve prints it)";
}

TEST(Renderer, KnowsItsCameras) {
  EXPECT_TRUE(is_camera("track"));
  EXPECT_TRUE(is_camera("top"));
  EXPECT_FALSE(is_camera("../etc"));
}

}  // namespace
}  // namespace set::render
