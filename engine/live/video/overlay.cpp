#include "engine/live/video/overlay.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace set::video {

void PlotHistory::add(double t, const Privileged& truth, const Privileged& estimate) {
  samples_.push_back({static_cast<float>(t), static_cast<float>(truth.h), static_cast<float>(estimate.h),
                      static_cast<float>(truth.vx), static_cast<float>(estimate.vx)});
  while (!samples_.empty() && samples_.front().t < t - window_) samples_.pop_front();
  while (samples_.size() > static_cast<size_t>(mjMAXLINEPNT)) samples_.pop_front();
}

void overlay_text(const PanelOverlay& o, std::string& labels, std::string& values, bool compact) {
  char buf[512];
  std::string state = o.state;
  if (!o.skill.empty()) state += " (" + o.skill + ")";
  if (compact) {  // a small panel: three short lines
    std::snprintf(buf, sizeof buf, "%.2f s\n%s\nvx %.2f yaw %.2f", o.time, state.c_str(), o.command.vx,
                  o.command.yaw_rate);
    labels = o.estimator + "\n\ncmd";
    values = buf;
    return;
  }
  std::snprintf(buf, sizeof buf, "%s\n%.2f s\n%s\nvx %.2f  vy %.2f  yaw %.2f\n%.2f m", o.estimator.c_str(), o.time,
                state.c_str(), o.command.vx, o.command.vy, o.command.yaw_rate, o.command.jump_height);
  values = buf;
  labels = "driver\ntime\nstate\ncommand\njump target";
  if (o.reset_triggers > 0) {
    labels += "\nresets";
    values += "\n" + std::to_string(o.reset_triggers);
  }
  if (!o.event.empty()) {
    labels += "\nevent";
    constexpr size_t kMaxEvent = 40;  // the full text of refusals is in record's notes
    values += "\n" + (o.event.size() > kMaxEvent ? o.event.substr(0, kMaxEvent - 3) + "..." : o.event);
  }
}

struct FrameCompositor::Gl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer = std::vector<unsigned char>(64 * 64 * 4);  // MuJoCo draws to its own FBO
  ~Gl() {
    if (context) OSMesaDestroyContext(context);
  }
};

namespace {

void style_figure(mjvFigure& f, const char* title, float lo, float hi) {
  mjv_defaultFigure(&f);
  std::snprintf(f.title, sizeof f.title, "%s", title);
  std::snprintf(f.xformat, sizeof f.xformat, "%%.0f");
  std::snprintf(f.yformat, sizeof f.yformat, "%%.2f");
  std::snprintf(f.minwidth, sizeof f.minwidth, "-0.00");
  std::snprintf(f.linename[0], sizeof f.linename[0], "true");
  std::snprintf(f.linename[1], sizeof f.linename[1], "est.");  // the driver, named in the text block
  f.flg_legend = 1;
  f.flg_extend = 1;
  f.flg_ticklabel[0] = 1;
  f.flg_ticklabel[1] = 1;
  f.gridsize[0] = 6;  // 1 s apart over the 5 s shown (4 s of data, 1 s for the legend)
  f.gridsize[1] = 4;
  f.linewidth = 2;
  const float figure[4] = {0.05f, 0.05f, 0.08f, 0.55f}, pane[4] = {0.0f, 0.0f, 0.0f, 0.35f};
  std::copy(figure, figure + 4, f.figurergba);
  std::copy(pane, pane + 4, f.panergba);
  const float legend[4] = {0.0f, 0.0f, 0.0f, 0.4f};
  std::copy(legend, legend + 4, f.legendrgba);
  const float truth[3] = {0.3f, 0.95f, 0.4f}, estimate[3] = {1.0f, 0.55f, 0.1f};
  std::copy(truth, truth + 3, f.linergb[0]);
  std::copy(estimate, estimate + 3, f.linergb[1]);
  f.range[1][0] = lo;
  f.range[1][1] = hi;
}

}  // namespace

void draw_panel_overlay(const PanelOverlay& overlay, const PlotHistory& plots, mjrRect viewport, mjvFigure& figure_h,
                        mjvFigure& figure_vx, const mjrContext* context) {
  // Plots: two side by side along the bottom, each about 47 % of the panel wide, 30 % high; left
  // out where they would be too small to read (MuJoCo's figure needs about 90 x 140 pixels).
  const bool compact = viewport.width < 480 || viewport.height < 360;
  const int margin = std::max(2, viewport.width / 100);
  const int fig_w = (viewport.width - 3 * margin) / 2;
  const int fig_h = static_cast<int>(viewport.height * 0.30);
  const auto& s = plots.samples();
  // The last window_s seconds end at 80 % of the width: the legend sits over the empty right part.
  const double t_now = std::max(plots.window(), overlay.time);
  const float x_lo = static_cast<float>(t_now - plots.window());
  const float x_hi = static_cast<float>(t_now + 0.25 * plots.window());
  for (int k = 0; k < 2 && fig_h >= 90 && fig_w >= 140; ++k) {
    mjvFigure& f = k == 0 ? figure_h : figure_vx;
    int n = 0;
    for (const auto& p : s) {
      f.linedata[0][2 * n] = p.t;
      f.linedata[1][2 * n] = p.t;
      f.linedata[0][2 * n + 1] = k == 0 ? p.h_true : p.vx_true;
      f.linedata[1][2 * n + 1] = k == 0 ? p.h_est : p.vx_est;
      ++n;
    }
    f.linepnt[0] = f.linepnt[1] = n;
    // Small panels: short titles and no legend (it would cover the plot); full ones name the lines.
    std::memset(f.title, 0, sizeof f.title);  // mjr_figure reads past the first NUL (subplot titles)
    std::snprintf(f.title, sizeof f.title, "%s",
                  compact ? (k == 0 ? "h [m]" : "vx [m/s]") : (k == 0 ? "trunk height h [m]" : "forward velocity vx [m/s]"));
    f.flg_legend = compact ? 0 : 1;
    f.range[0][0] = x_lo;
    f.range[0][1] = x_hi;
    f.range[1][0] = k == 0 ? 0.0f : -0.5f;  // y: fixed unless the data leave it (then extended,
    f.range[1][1] = k == 0 ? 0.6f : 2.5f;   // for as long as they are in the window)
    mjrRect r{viewport.left + margin + k * (fig_w + margin), viewport.bottom + margin, fig_w, fig_h};
    mjr_figure(r, &f, context);
  }
  std::string labels, values;
  overlay_text(overlay, labels, values, compact);
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, labels.c_str(), values.c_str(), context);
}

namespace {

int font_scale_for(int height) { return height <= 560 ? mjFONTSCALE_100 : height <= 900 ? mjFONTSCALE_150 : mjFONTSCALE_200; }

// A model copy whose off-screen buffer fits width × height, single-sampled: 2-D drawing only.
mjModel* overlay_model(const mjModel* model, int width, int height) {
  mjModel* m = mj_copyModel(nullptr, model);
  m->vis.global.offwidth = width;
  m->vis.global.offheight = height;
  m->vis.quality.offsamples = 0;
  m->vis.quality.shadowsize = 64;
  return m;
}

void read_bound_framebuffer(int width, int height, unsigned char* rgb) {
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, rgb);
}

}  // namespace

OverlayPainter::OverlayPainter(const mjModel* model, int width, int height) : width_(width), height_(height) {
  if (width < 16 || height < 16 || width > 4096 || height > 4096)
    throw std::invalid_argument("overlay size must be within 16..4096 pixels");
  model_ = overlay_model(model, width, height);
  // mjr_makeContext binds buffers of its own; the renderer's (bound since it was made) must stay
  // bound for its next frame, so put them back.
  GLint draw_fb = 0, read_fb = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_fb);
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_fb);
  mjr_defaultContext(&context_);
  mjr_makeContext(model_, &context_, font_scale_for(height));
  context_made_ = true;
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(draw_fb));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read_fb));
  fig_h_ = std::make_unique<mjvFigure>();
  fig_vx_ = std::make_unique<mjvFigure>();
  style_figure(*fig_h_, "trunk height h [m]", 0.0f, 0.6f);
  style_figure(*fig_vx_, "forward velocity vx [m/s]", -0.5f, 2.5f);
}

OverlayPainter::~OverlayPainter() {
  if (context_made_) mjr_freeContext(&context_);
  if (model_) mj_deleteModel(model_);
}

bool OverlayPainter::paint(const std::vector<unsigned char>& rendered, const PanelOverlay& overlay,
                           const PlotHistory& plots, std::vector<unsigned char>& out) {
  const size_t bytes = static_cast<size_t>(width_) * height_ * 3;
  if (verified_ < 0 || rendered.size() != bytes) return false;
  out.resize(bytes);
  if (verified_ == 0) {  // is an off-screen framebuffer bound, and does it hold the renderer's picture?
    GLint read_fb = 0;
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_fb);
    read_bound_framebuffer(width_, height_, out.data());
    verified_ = read_fb != 0 && glGetError() == GL_NO_ERROR && out == rendered ? 1 : -1;
    if (verified_ < 0) return false;
  }
  draw_panel_overlay(overlay, plots, mjrRect{0, 0, width_, height_}, *fig_h_, *fig_vx_, &context_);
  read_bound_framebuffer(width_, height_, out.data());
  return true;
}

FrameCompositor::FrameCompositor(const mjModel* model, int width, int height)
    : gl_(std::make_unique<Gl>()), width_(width), height_(height) {
  if (width < 16 || height < 16 || width > 4096 || height > 4096)
    throw std::invalid_argument("frame size must be within 16..4096 pixels");
  gl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (!gl_->context) throw std::runtime_error("OSMesa: could not create a GL context (is libosmesa6 installed?)");
  if (!OSMesaMakeCurrent(gl_->context, gl_->buffer.data(), GL_UNSIGNED_BYTE, 64, 64))
    throw std::runtime_error("OSMesa: could not make the GL context current");
  self_ = GlContextRef::current();

  model_ = overlay_model(model, width, height);
  mjr_defaultContext(&context_);
  mjr_makeContext(model_, &context_, font_scale_for(height));
  context_made_ = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN || context_.offWidth < width || context_.offHeight < height)
    throw std::runtime_error("MuJoCo: the compositor's off-screen buffer is not available");
  fig_h_ = std::make_unique<mjvFigure>();
  fig_vx_ = std::make_unique<mjvFigure>();
  style_figure(*fig_h_, "trunk height h [m]", 0.0f, 0.6f);
  style_figure(*fig_vx_, "forward velocity vx [m/s]", -0.5f, 2.5f);
  rgb_.resize(static_cast<size_t>(3) * width * height);
}

FrameCompositor::~FrameCompositor() {
  if (context_made_) {
    try {
      self_.make_current();
      mjr_freeContext(&context_);
    } catch (...) {
    }
  }
  if (model_) mj_deleteModel(model_);
}

void FrameCompositor::begin() {
  self_.make_current();
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
}

void FrameCompositor::draw_image(const unsigned char* rgb, int w, int h, int left, int bottom) {
  mjr_drawPixels(rgb, nullptr, mjrRect{left, bottom, w, h}, &context_);
}

void FrameCompositor::draw_overlay(const PanelOverlay& overlay, const PlotHistory& plots, mjrRect viewport) {
  draw_panel_overlay(overlay, plots, viewport, *fig_h_, *fig_vx_, &context_);
}

const std::vector<unsigned char>& FrameCompositor::end() {
  mjr_readPixels(rgb_.data(), nullptr, mjrRect{0, 0, width_, height_}, &context_);
  return rgb_;
}

}  // namespace set::video
