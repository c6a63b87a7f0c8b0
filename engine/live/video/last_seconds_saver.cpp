#include "engine/live/video/last_seconds_saver.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <ctime>
#include <future>
#include <memory>
#include <vector>

#include "engine/live/render/renderer.h"
#include "engine/live/video/history_render.h"
#include "engine/live/video/output_folder.h"

namespace set::video {

namespace {

// Linux keeps a niceness per thread, and a child process starts with its parent thread's: so the
// render thread and the ffmpeg it spawns both yield to the sim thread.
void lower_this_threads_priority(int nice) {
  if (nice <= 0) return;
  errno = 0;
  const int now = getpriority(PRIO_PROCESS, static_cast<id_t>(gettid()));
  if (errno == 0) setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), std::min(19, now + nice));
}

}  // namespace

int clip_stride(double history_rate) {
  return std::max(1, static_cast<int>(std::ceil(history_rate / kMaxClipFps - 1e-9)));
}

int clip_fps(double history_rate) { return static_cast<int>(std::lround(history_rate / clip_stride(history_rate))); }

LastSecondsSaver::LastSecondsSaver(const session::Session& session, LastSecondsOptions options)
    : session_(session),
      options_(std::move(options)),
      folder_(options_.dir, "set-inspector-last", "folder", "the clips") {}

LastSecondsSaver::~LastSecondsSaver() {
  cancel_ = true;
  if (worker_.joinable()) worker_.join();
}

SaveJob LastSecondsSaver::start(const SaveLastRequest& request) {
  if (!render::is_camera(request.camera))
    throw std::invalid_argument("camera: unknown camera '" + request.camera + "'");
  const int stride = clip_stride(session_.history().rate()), fps = clip_fps(session_.history().rate());
  try {
    check_video_format(request.width, request.height, fps);
  } catch (const VideoError& e) {
    throw std::invalid_argument(std::string("width: ") + e.what());
  }
  auto frames = std::make_shared<std::vector<session::HistoryFrame>>();
  std::filesystem::path file;
  SaveJob job;
  {
    std::lock_guard lock(mutex_);
    if (busy_) throw RecorderBusy("a clip of the last seconds is being made: wait for it to finish");
    if (worker_.joinable()) worker_.join();  // the previous one has finished
    if (session_.history().last(request.seconds, *frames, stride) == 0)
      throw RecorderBusy("nothing to save yet: no sim time has passed");
    try {
      file = folder_.stamped_mp4("last", count_ + 1);
    } catch (const VideoError& e) {
      error_ = e.what();
      throw;
    }
    job.number = ++count_;
    job.frames = static_cast<long>(frames->size());
    job.duration = static_cast<double>(job.frames) / fps;
    job.from = frames->front().time;
    job.to = frames->back().time;
    busy_ = true;
    done_ = 0;
    total_ = job.frames;
    error_.clear();
    cancel_ = false;
  }

  const Mp4Options mp4{.width = request.width,
                       .height = request.height,
                       .fps = fps,
                       .ffmpeg = options_.ffmpeg,
                       .preset = options_.preset,
                       .crf = options_.crf};
  HistoryRenderOptions ro;
  ro.camera = request.camera;
  ro.overlay = request.overlay;
  ro.estimator_names = session_.estimator_names();
  ro.cancel = &cancel_;
  ro.progress = [this](long done, long) {
    std::lock_guard lock(mutex_);
    done_ = done;
  };
  auto started = std::make_shared<std::promise<void>>();
  std::future<void> running = started->get_future();
  const auto t0 = std::chrono::steady_clock::now();
  const auto finish = [this](std::optional<SavedClip> clip, const std::string& error) {
    {
      std::lock_guard lock(mutex_);
      busy_ = false;
      error_ = error;
      if (clip) {
        std::error_code ec;
        if (folder_.owned() && last_ && last_->file != clip->file) std::filesystem::remove(last_->file, ec);  // keep one
        last_ = std::move(clip);
      }
    }
    idle_cv_.notify_all();
  };
  // Made under the lock: the worker's first lock waits until worker_ holds it.
  std::unique_lock lock(mutex_);
  worker_ = std::thread([this, frames, file, mp4, ro, started, t0, job, request, finish] {
    lower_this_threads_priority(options_.nice);
    std::unique_ptr<Mp4Writer> writer;
    try {
      writer = std::make_unique<Mp4Writer>(file, mp4);  // starts ffmpeg (inherits this thread's niceness)
    } catch (const VideoError& e) {
      finish(std::nullopt, e.what());
      started->set_exception(std::current_exception());
      return;
    }
    started->set_value();
    try {
      HistoryRenderResult r = render_history(session_.model(), session_.trunk_body(), *frames, *writer, ro);
      SavedClip clip;
      clip.number = job.number;
      clip.file = file;
      clip.frames = r.frames;
      clip.duration = static_cast<double>(r.frames) / mp4.fps;
      std::error_code ec;
      clip.bytes = std::filesystem::file_size(file, ec);
      clip.render_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      clip.width = mp4.width;
      clip.height = mp4.height;
      clip.camera = request.camera;
      finish(std::move(clip), "");
    } catch (const std::exception& e) {
      finish(std::nullopt, std::string("saving the last seconds failed: ") + e.what());
    }
  });
  lock.unlock();
  running.get();  // rethrows the VideoError of an ffmpeg that did not start
  return job;
}

SaveLastStatus LastSecondsSaver::status() const {
  std::lock_guard lock(mutex_);
  SaveLastStatus s;
  s.busy = busy_;
  s.number = busy_ ? count_ : 0;
  s.done = busy_ ? done_ : 0;
  s.total = busy_ ? total_ : 0;
  s.error = error_;
  s.last = last_;
  return s;
}

std::optional<SavedClip> LastSecondsSaver::last() const {
  std::lock_guard lock(mutex_);
  return last_;
}

bool LastSecondsSaver::wait_idle(std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  return idle_cv_.wait_for(lock, timeout, [&] { return !busy_; });
}

std::filesystem::path LastSecondsSaver::folder_in_use() const {
  std::lock_guard lock(mutex_);
  return folder_.made();
}

}  // namespace set::video
