#pragma once
// Off-screen rendering of the robot with OSMesa (software GL, no display, no EGL). The renderer
// owns its own mjModel copy (off-screen buffer size and quality set before the GL context is
// made) and its own mjData, filled from a qpos copy: it never touches the sim's mjData.
// Every call must come from the thread that constructed it (the GL context is current there).
#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

namespace set::render {

struct RenderOptions {
  int width = 640, height = 480;  // the off-screen buffer is made this big
  int offsamples = -1;            // MSAA samples; -1 keeps the model's (scene.xml: 0)
  int shadowsize = -1;            // shadow map size; -1 keeps the model's (scene.xml: 1024)
  int jpeg_quality = 80;
  bool shadows = true;
  // The floor's reflectance is 0.05: barely visible, but a second pass over the robot in llvmpipe.
  bool reflections = false;
  // Tessellation of spheres, capsules and cylinders (MuJoCo's vis.quality); -1 keeps the model's.
  // llvmpipe transforms every vertex on the calling thread: fewer slices, less of that work.
  int numslices = -1, numstacks = -1;
  bool skybox = true;  // off: the clear colour behind the floor (one full-screen textured pass less)
};

// track: follows the trunk from behind-left; side, front, top: follow it from fixed directions;
// fixed: a world-fixed overview of the area around the start.
const std::vector<std::string>& camera_names();
bool is_camera(const std::string& name);

class Renderer {
 public:
  // Makes the OSMesa context on this thread. Throws std::runtime_error when that fails.
  Renderer(const mjModel* model, int trunk_body, const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders the pose qpos (nq values) from the named camera into rgb(); overlay may be empty.
  // read_back false leaves the picture in the framebuffer only (rgb() keeps the previous frame).
  // A tracking camera moves its look-at a fifth of the way to the trunk's subtree centre of mass
  // per render (MuJoCo's smoothing); settle puts it there at once: the first frame of a clip, a
  // review's jump in time.
  void render(const double* qpos, const std::string& camera, const std::string& overlay = "", bool read_back = true,
              bool settle = false);
  // The last frame: width × height × 3 bytes, bottom row first (OpenGL order).
  const std::vector<unsigned char>& rgb() const { return rgb_; }
  // JPEG of the last frame, top row first (libturbojpeg flips while encoding).
  std::vector<unsigned char> encode_jpeg(int quality = -1);
  int width() const { return options_.width; }
  int height() const { return options_.height; }
  const std::string& gl_renderer() const { return gl_renderer_; }

 private:
  struct Gl;  // OSMesa context and its buffer
  std::unique_ptr<Gl> gl_;
  RenderOptions options_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  int trunk_body_ = 0;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  std::vector<unsigned char> rgb_;
  void* jpeg_ = nullptr;  // tjhandle
  std::string gl_renderer_;
};

}  // namespace set::render
