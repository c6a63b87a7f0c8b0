#include "engine/live/render/renderer.h"

#include <GL/osmesa.h>
#include <turbojpeg.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include "common/text.h"

namespace set::render {

namespace {

struct CameraPose {
  const char* name;
  double azimuth, elevation, distance;  // deg, deg, m
  bool tracking;
};

constexpr CameraPose kCameras[] = {
    {"track", 135, -18, 1.4, true}, {"side", 90, -8, 1.6, true},     {"front", 180, -8, 1.6, true},
    {"top", 90, -89, 2.2, true},    {"fixed", 120, -25, 4.0, false},
};

}  // namespace

const std::vector<std::string>& camera_names() {
  static const std::vector<std::string> names = names_of(kCameras);
  return names;
}

bool is_camera(const std::string& name) {
  const auto& n = camera_names();
  return std::find(n.begin(), n.end(), name) != n.end();
}

struct Renderer::Gl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer = std::vector<unsigned char>(64 * 64 * 4);  // MuJoCo draws to its own FBO
  ~Gl() {
    if (context) OSMesaDestroyContext(context);
  }
};

Renderer::Renderer(const mjModel* model, int trunk_body, const RenderOptions& options)
    : gl_(std::make_unique<Gl>()), options_(options), trunk_body_(trunk_body) {
  if (options_.width < 16 || options_.height < 16 || options_.width > 4096 || options_.height > 4096)
    throw std::invalid_argument("render size must be within 16..4096 pixels");
  // llvmpipe would take every core; one thread leaves the sim thread its own.
  setenv("LP_NUM_THREADS", "1", 0);
  gl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (!gl_->context) throw std::runtime_error("OSMesa: could not create a GL context (is libosmesa6 installed?)");
  if (!OSMesaMakeCurrent(gl_->context, gl_->buffer.data(), GL_UNSIGNED_BYTE, 64, 64))
    throw std::runtime_error("OSMesa: could not make the GL context current");
  if (const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER))) gl_renderer_ = r;

  model_ = mj_copyModel(nullptr, model);
  // MuJoCo 2.2.2 fixes the off-screen buffer when the context is made: size and quality first.
  // Exactly the frame's size: a bigger buffer (scene.xml asks for 1920 x 1080) costs llvmpipe about
  // a tenth more per 640 x 480 frame (measured, bench_record).
  model_->vis.global.offwidth = options_.width;
  model_->vis.global.offheight = options_.height;
  if (options_.offsamples >= 0) model_->vis.quality.offsamples = options_.offsamples;
  if (options_.shadowsize >= 0) model_->vis.quality.shadowsize = options_.shadowsize;
  if (options_.numslices >= 3) model_->vis.quality.numslices = options_.numslices;
  if (options_.numstacks >= 2) model_->vis.quality.numstacks = options_.numstacks;
  data_ = mj_makeData(model_);

  mjv_defaultScene(&scene_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  mjv_makeScene(model_, &scene_, 2000);
  scene_.flags[mjRND_SHADOW] = options_.shadows ? 1 : 0;
  scene_.flags[mjRND_REFLECTION] = options_.reflections ? 1 : 0;
  scene_.flags[mjRND_SKYBOX] = options_.skybox ? 1 : 0;
  mjr_makeContext(model_, &context_, mjFONTSCALE_150);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN)
    throw std::runtime_error("MuJoCo: the off-screen buffer is not available");
  rgb_.resize(static_cast<size_t>(3) * options_.width * options_.height);
  jpeg_ = tjInitCompress();
  if (!jpeg_) throw std::runtime_error("libturbojpeg: tjInitCompress failed");
}

Renderer::~Renderer() {
  if (jpeg_) tjDestroy(static_cast<tjhandle>(jpeg_));
  if (model_) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
  }
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

void Renderer::render(const double* qpos, const std::string& camera, const std::string& overlay, bool read_back,
                      bool settle) {
  mju_copy(data_->qpos, qpos, model_->nq);
  mj_fwdPosition(model_, data_);  // poses, CoMs and camera/light positions from qpos alone

  const CameraPose* pose = &kCameras[0];
  for (const auto& c : kCameras)
    if (camera == c.name) pose = &c;
  if (pose->tracking) {
    camera_.type = mjCAMERA_TRACKING;
    camera_.trackbodyid = trunk_body_;
    if (settle) mju_copy3(camera_.lookat, data_->subtree_com + 3 * trunk_body_);
  } else {
    camera_.type = mjCAMERA_FREE;
    camera_.lookat[0] = 0.5, camera_.lookat[1] = 0, camera_.lookat[2] = 0.2;
  }
  camera_.azimuth = pose->azimuth;
  camera_.elevation = pose->elevation;
  camera_.distance = pose->distance;

  mjrRect viewport = {0, 0, options_.width, options_.height};
  mjv_updateScene(model_, data_, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  mjr_render(viewport, &scene_, &context_);
  if (!overlay.empty()) mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, overlay.c_str(), nullptr, &context_);
  if (read_back) mjr_readPixels(rgb_.data(), nullptr, viewport, &context_);
}

std::vector<unsigned char> Renderer::encode_jpeg(int quality) {
  if (quality < 0) quality = options_.jpeg_quality;
  unsigned char* out = nullptr;
  unsigned long size = 0;
  int rc = tjCompress2(static_cast<tjhandle>(jpeg_), rgb_.data(), options_.width, 0, options_.height, TJPF_RGB, &out,
                       &size, TJSAMP_420, quality, TJFLAG_BOTTOMUP | TJFLAG_FASTDCT);
  if (rc != 0) {
    std::string why = tjGetErrorStr2(static_cast<tjhandle>(jpeg_));
    if (out) tjFree(out);
    throw std::runtime_error("libturbojpeg: " + why);
  }
  std::vector<unsigned char> jpeg(out, out + size);
  tjFree(out);
  return jpeg;
}

}  // namespace set::render
