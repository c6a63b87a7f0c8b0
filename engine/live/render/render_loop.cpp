#include "engine/live/render/render_loop.h"

#include <chrono>
#include <cstdio>
#include <deque>

namespace set::render {

using Clock = std::chrono::steady_clock;

RenderLoop::RenderLoop(session::Session& session, RenderOptions options, double max_fps)
    : session_(session), options_(options), max_fps_(max_fps) {}

RenderLoop::~RenderLoop() { stop(); }

void RenderLoop::start() {
  if (thread_.joinable()) return;
  stopping_ = false;
  thread_ = std::thread([this] { run(); });
}

void RenderLoop::stop() {
  stopping_ = true;
  if (thread_.joinable()) thread_.join();
  frames_.wake_all();
}

bool RenderLoop::set_camera(const std::string& name) {
  if (!is_camera(name)) return false;
  std::lock_guard lock(mutex_);
  camera_ = name;
  return true;
}

void RenderLoop::set_sink(FrameSink* sink) {
  std::lock_guard lock(sink_mutex_);
  sink_ = sink;
}

std::string RenderLoop::camera() const {
  std::lock_guard lock(mutex_);
  return camera_;
}

std::string RenderLoop::failure() const {
  std::lock_guard lock(mutex_);
  return failure_;
}

RenderLoopStats RenderLoop::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void RenderLoop::run() {
  std::unique_ptr<Renderer> renderer;
  try {
    renderer = std::make_unique<Renderer>(session_.model(), session_.trunk_body(), options_);
  } catch (const std::exception& e) {
    std::lock_guard lock(mutex_);
    failure_ = e.what();
    ready_ = true;
    return;
  }
  ready_ = true;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / max_fps_));
  uint64_t last_pose = 0;
  std::string last_camera;
  Clock::time_point last_frame{}, next_due = Clock::now();
  std::deque<Clock::time_point> recent;  // publish times over the last second
  double render_ms = 0, jpeg_ms = 0;
  while (!stopping_) {
    std::string camera = this->camera();
    session::SessionStatus status = session_.status();
    bool camera_changed = camera != last_camera;
    bool pose_changed = status.pose_seq != last_pose;
    auto now = Clock::now();
    bool recording = false;
    {
      std::lock_guard lock(sink_mutex_);
      recording = sink_ && sink_->wants_frames();
    }
    bool watched = viewers_ > 0 || recording;
    bool want =
        last_pose == 0 || camera_changed || (pose_changed && (watched || now - last_frame > std::chrono::seconds(1)));
    if (!want) {
      session_.wait_pose(status.pose_seq, std::chrono::milliseconds(50));
      continue;
    }
    if (now < next_due) {
      std::this_thread::sleep_until(std::min(next_due, now + std::chrono::milliseconds(50)));
      continue;
    }
    session::PoseSnapshot pose = session_.pose();
    if (pose.qpos.empty()) {
      session_.wait_pose(0, std::chrono::milliseconds(50));
      continue;
    }
    auto t0 = Clock::now();
    renderer->render(pose.qpos.data(), camera, session::pose_overlay(pose), true, pose.reviewed);
    auto t1 = Clock::now();
    auto frame = std::make_shared<Frame>();
    frame->jpeg = renderer->encode_jpeg();
    auto t2 = Clock::now();
    frame->sim_time = pose.scenario_time;
    {
      std::lock_guard lock(sink_mutex_);
      if (sink_ && sink_->wants_frames())
        sink_->take(renderer->rgb().data(), renderer->width(), renderer->height(), frame->sim_time);
    }
    frame->pose_seq = pose.seq;
    frame->rendered_at = t2;
    frame->width = renderer->width();
    frame->height = renderer->height();
    frame->camera = camera;
    frames_.publish(std::move(frame));

    last_pose = pose.seq;
    last_camera = camera;
    last_frame = t2;
    next_due = std::max(next_due + period, t2 - period);
    recent.push_back(t2);
    while (!recent.empty() && t2 - recent.front() > std::chrono::seconds(1)) recent.pop_front();
    double r = std::chrono::duration<double, std::milli>(t1 - t0).count();
    double j = std::chrono::duration<double, std::milli>(t2 - t1).count();
    render_ms = render_ms == 0 ? r : 0.9 * render_ms + 0.1 * r;
    jpeg_ms = jpeg_ms == 0 ? j : 0.9 * jpeg_ms + 0.1 * j;
    std::lock_guard lock(mutex_);
    stats_.fps = static_cast<double>(recent.size());
    stats_.render_ms = render_ms;
    stats_.jpeg_ms = jpeg_ms;
    ++stats_.frames;
  }
}

}  // namespace set::render
