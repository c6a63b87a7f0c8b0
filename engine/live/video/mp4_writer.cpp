#include "engine/live/video/mp4_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <vector>

#include "common/output_path.h"

extern char** environ;

namespace set::video {

namespace {

std::string errno_text(int e) { return std::strerror(e); }

// A memory file for a child's output: nothing on disk, read back with pread.
int memory_file(const char* name) {
  int fd = memfd_create(name, MFD_CLOEXEC);
  if (fd < 0) throw VideoError(std::string("memfd_create: ") + errno_text(errno));
  return fd;
}

std::string read_all(int fd, size_t limit = 1 << 16) {
  std::string s;
  if (fd < 0) return s;
  char buf[4096];
  off_t at = 0;
  while (s.size() < limit) {
    ssize_t n = pread(fd, buf, sizeof buf, at);
    if (n <= 0) break;
    s.append(buf, static_cast<size_t>(n));
    at += n;
  }
  return s;
}

std::string trimmed(std::string s, size_t keep_tail = 1200) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  while (!s.empty() && (s.front() == '\n' || s.front() == ' ')) s.erase(s.begin());
  if (s.size() > keep_tail) s = "..." + s.substr(s.size() - keep_tail);
  return s;
}

// Starts `argv` with stdin = in_fd (or /dev/null when < 0), stdout = out_fd (or /dev/null),
// stderr = err_fd; every descriptor above 2 closed; default signals; own process group.
// Returns 0 and the pid, or the posix_spawn error.
int spawn_isolated(const std::vector<std::string>& args, int in_fd, int out_fd, int err_fd, pid_t* pid) {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_init(&attr);
  if (in_fd >= 0)
    posix_spawn_file_actions_adddup2(&actions, in_fd, 0);
  else
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  if (out_fd >= 0)
    posix_spawn_file_actions_adddup2(&actions, out_fd, 1);
  else
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, err_fd, 2);
  // The web server's accepted sockets are not close-on-exec: close everything above stderr.
  posix_spawn_file_actions_addclosefrom_np(&actions, 3);

  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int s : {SIGPIPE, SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGCHLD}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attr, &none);         // serve blocks SIGINT/SIGTERM in its threads
  posix_spawnattr_setsigdefault(&attr, &defaults);  // we ignore SIGPIPE; the child must not
  posix_spawnattr_setpgroup(&attr, 0);              // a terminal's Ctrl-C reaches us, not ffmpeg
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);

  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int rc = posix_spawnp(pid, argv[0], &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  return rc;
}

int wait_status(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::string missing_ffmpeg_text(const std::string& program) {
  return "cannot run '" + program +
         "': not installed or not on PATH (Debian: apt-get install --no-install-recommends ffmpeg, or run "
         "scripts/setup.sh)";
}

void ignore_sigpipe_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction old {};
    sigaction(SIGPIPE, nullptr, &old);
    if (!(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_DFL) signal(SIGPIPE, SIG_IGN);
  });
}

std::atomic<unsigned> temp_counter{0};

}  // namespace

void check_video_format(int width, int height, int fps) {
  if (width < 16 || height < 16 || width > 4096 || height > 4096)
    throw VideoError("video size " + std::to_string(width) + "x" + std::to_string(height) +
                     " is outside 16x16..4096x4096");
  if (width % 2 || height % 2)
    throw VideoError("video size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": width and height must be even (H.264 in yuv420p, the format browsers play)");
  if (fps < 1 || fps > 240) throw VideoError("fps " + std::to_string(fps) + " is outside 1..240");
}

void check_output_path(const std::filesystem::path& out) {
  try {
    check_output_file(out);
  } catch (const OutputPathError& e) {
    throw VideoError(e.what());
  }
}

std::string ffmpeg_version(const std::string& program) {
  int out = -1, err = -1;
  try {
    out = memory_file("ffmpeg-version");
    err = memory_file("ffmpeg-version-err");
  } catch (const std::exception&) {
    if (out >= 0) close(out);
    return "";
  }
  pid_t pid = -1;
  int rc = spawn_isolated({program, "-hide_banner", "-version"}, -1, out, err, &pid);
  std::string line;
  if (rc == 0 && wait_status(pid) == 0) {
    line = read_all(out, 4096);
    line = line.substr(0, line.find('\n'));
  }
  close(out);
  close(err);
  return line;
}

Mp4Writer::Mp4Writer(const std::filesystem::path& out, const Mp4Options& options) : options_(options), out_(out) {
  check_video_format(options_.width, options_.height, options_.fps);
  check_output_path(out_);
  if (options_.crf < 0 || options_.crf > 51) throw VideoError("crf " + std::to_string(options_.crf) + " is outside 0..51");
  ignore_sigpipe_once();

  // The temporary file beside the target (same filesystem: the rename is atomic), hidden.
  int fd = -1;
  while (fd < 0) {
    tmp_ = out_.parent_path() / ("." + out_.filename().string() + ".part-" + std::to_string(getpid()) + "-" +
                                 std::to_string(temp_counter++));
    fd = open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0 && errno != EEXIST) {
      int e = errno;
      tmp_.clear();
      throw VideoError("cannot write '" + out_.string() + "': " + errno_text(e));
    }
  }
  close(fd);

  int fds[2];
  try {
    log_ = memory_file("ffmpeg-stderr");
    if (pipe2(fds, O_CLOEXEC) != 0) throw VideoError(std::string("pipe: ") + errno_text(errno));
  } catch (...) {
    abort();
    throw;
  }
  pipe_ = fds[1];
  fcntl(pipe_, F_SETPIPE_SZ, 1 << 20);  // fewer wake-ups per frame; the default 64 KiB also works

  const std::string size = std::to_string(options_.width) + "x" + std::to_string(options_.height);
  std::vector<std::string> args = {options_.ffmpeg, "-hide_banner", "-nostats", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size, "-r",
                                   std::to_string(options_.fps), "-i", "-"};
  if (options_.flip_vertical) args.insert(args.end(), {"-vf", "vflip"});
  args.insert(args.end(), {"-c:v", "libx264", "-preset", options_.preset, "-crf", std::to_string(options_.crf),
                           "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", tmp_.string()});
  int rc = spawn_isolated(args, fds[0], -1, log_, &pid_);
  close(fds[0]);
  if (rc != 0) {
    pid_ = -1;
    abort();
    if (rc == ENOENT || rc == EACCES) throw VideoError(missing_ffmpeg_text(options_.ffmpeg));
    throw VideoError("cannot start '" + options_.ffmpeg + "': " + errno_text(rc));
  }
}

Mp4Writer::~Mp4Writer() {
  if (!done_) abort();
}

std::string Mp4Writer::ffmpeg_messages() const { return trimmed(read_all(log_)); }

int Mp4Writer::wait_child() {
  if (pid_ <= 0) return -1;
  int status = wait_status(pid_);
  pid_ = -1;
  return status;
}

void Mp4Writer::write_frame(const unsigned char* rgb) {
  if (done_ || pipe_ < 0) throw VideoError("the video writer is closed");
  const size_t bytes = static_cast<size_t>(options_.width) * options_.height * 3;
  size_t at = 0;
  while (at < bytes) {
    ssize_t n = write(pipe_, rgb + at, bytes - at);
    if (n < 0) {
      if (errno == EINTR) continue;
      int e = errno;
      close(pipe_);
      pipe_ = -1;
      int status = wait_child();
      std::string why = ffmpeg_messages();
      abort();
      throw VideoError("ffmpeg stopped at frame " + std::to_string(frames_) + " (" +
                       (e == EPIPE ? "exit status " + std::to_string(status) : errno_text(e)) + ")" +
                       (why.empty() ? "" : ": " + why));
    }
    at += static_cast<size_t>(n);
  }
  ++frames_;
}

void Mp4Writer::finish() {
  if (done_) return;
  if (pipe_ < 0 && pid_ < 0) throw VideoError("the video writer was aborted");
  if (frames_ == 0) {
    abort();
    throw VideoError("no frames were written: '" + out_.string() + "' not made");
  }
  close(pipe_);
  pipe_ = -1;
  int status = wait_child();
  if (status != 0) {
    std::string why = ffmpeg_messages();
    abort();
    throw VideoError("ffmpeg failed (exit status " + std::to_string(status) + ")" + (why.empty() ? "" : ": " + why));
  }
  std::error_code ec;
  if (std::filesystem::file_size(tmp_, ec) == 0 || ec) {
    abort();
    throw VideoError("ffmpeg exited 0 but wrote nothing to '" + out_.string() + "'");
  }
  std::filesystem::rename(tmp_, out_, ec);
  if (ec) {
    abort();
    throw VideoError("cannot move the finished video onto '" + out_.string() + "': " + ec.message());
  }
  tmp_.clear();
  if (log_ >= 0) close(log_);
  log_ = -1;
  done_ = true;
}

void Mp4Writer::abort() {
  if (pid_ > 0) kill(pid_, SIGKILL);
  if (pipe_ >= 0) close(pipe_);
  pipe_ = -1;
  wait_child();
  if (!tmp_.empty()) {
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
    tmp_.clear();
  }
  if (log_ >= 0) close(log_);
  log_ = -1;
}

}  // namespace set::video
