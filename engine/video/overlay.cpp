#include "engine/video/overlay.h"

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

void overlay_text(const PanelOverlay& o, std::string& labels, std::string& values) {
  char buf[512];
  std::string state = o.state;
  if (!o.skill.empty()) state += " (" + o.skill + ")";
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
    values += "\n" + o.event;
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
  std::snprintf(f.linename[1], sizeof f.linename[1], "estimate");
  f.flg_legend = 1;
  f.flg_extend = 1;
  f.flg_ticklabel[0] = 1;
  f.flg_ticklabel[1] = 1;
  f.gridsize[0] = 5;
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

FrameCompositor::FrameCompositor(const mjModel* model, int width, int height)
    : gl_(std::make_unique<Gl>()), width_(width), height_(height) {
  if (width < 16 || height < 16 || width > 4096 || height > 4096)
    throw std::invalid_argument("frame size must be within 16..4096 pixels");
  gl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (!gl_->context) throw std::runtime_error("OSMesa: could not create a GL context (is libosmesa6 installed?)");
  if (!OSMesaMakeCurrent(gl_->context, gl_->buffer.data(), GL_UNSIGNED_BYTE, 64, 64))
    throw std::runtime_error("OSMesa: could not make the GL context current");
  self_ = GlContextRef::current();

  model_ = mj_copyModel(nullptr, model);
  model_->vis.global.offwidth = width;
  model_->vis.global.offheight = height;
  model_->vis.quality.offsamples = 0;  // 2-D only: no multisampling, so readPixels needs no resolve
  model_->vis.quality.shadowsize = 64;
  mjr_defaultContext(&context_);
  int scale = height <= 560 ? mjFONTSCALE_100 : height <= 900 ? mjFONTSCALE_150 : mjFONTSCALE_200;
  mjr_makeContext(model_, &context_, scale);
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
  // Plots: two side by side along the bottom, each about 47 % of the panel wide, 30 % high.
  const int margin = std::max(2, viewport.width / 100);
  const int fig_w = (viewport.width - 3 * margin) / 2;
  const int fig_h = std::max(40, static_cast<int>(viewport.height * 0.30));
  const auto& s = plots.samples();
  const double t_now = overlay.time;
  const float x_hi = static_cast<float>(std::max(plots.window(), t_now));
  const float x_lo = static_cast<float>(x_hi - plots.window());
  for (int k = 0; k < 2; ++k) {
    mjvFigure& f = k == 0 ? *fig_h_ : *fig_vx_;
    int n = 0;
    for (const auto& p : s) {
      f.linedata[0][2 * n] = p.t;
      f.linedata[1][2 * n] = p.t;
      f.linedata[0][2 * n + 1] = k == 0 ? p.h_true : p.vx_true;
      f.linedata[1][2 * n + 1] = k == 0 ? p.h_est : p.vx_est;
      ++n;
    }
    f.linepnt[0] = f.linepnt[1] = n;
    f.range[0][0] = x_lo;
    f.range[0][1] = x_hi;
    std::snprintf(f.linename[1], sizeof f.linename[1], "est. %s", overlay.estimator.c_str());
    mjrRect r{viewport.left + margin + k * (fig_w + margin), viewport.bottom + margin, fig_w, fig_h};
    mjr_figure(r, &f, &context_);
  }
  std::string labels, values;
  overlay_text(overlay, labels, values);
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, labels.c_str(), values.c_str(), &context_);
}

const std::vector<unsigned char>& FrameCompositor::end() {
  mjr_readPixels(rgb_.data(), nullptr, mjrRect{0, 0, width_, height_}, &context_);
  return rgb_;
}

}  // namespace set::video
