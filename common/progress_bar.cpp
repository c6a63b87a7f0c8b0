#include "common/progress_bar.h"

#include <cstdio>

#include <unistd.h>

namespace set {

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) != 0; }

std::string format_duration(double seconds) {
  if (!(seconds >= 0)) return "?";
  long s = static_cast<long>(seconds + 0.5);
  char text[32];
  if (s >= 3600) std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60) std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(text, sizeof text, "%lds", s);
  return text;
}

ProgressBar::ProgressBar(bool enabled, std::string label, long total)
    : enabled_(enabled), label_(std::move(label)), total_(total), start_(std::chrono::steady_clock::now()),
      terminal_(stderr_is_terminal()) {
  std::lock_guard<std::mutex> lock(mutex_);
  draw_locked("");
}

ProgressBar::~ProgressBar() {
  if (enabled_ && terminal_) std::fprintf(stderr, "\n");
}

double ProgressBar::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressBar::advance(long count, const std::string& extra) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += count;
  draw_locked(extra);
}

void ProgressBar::set(long done, const std::string& extra) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ = done;
  draw_locked(extra);
}

void ProgressBar::draw_locked(const std::string& extra) {
  if (!enabled_) return;
  if (!terminal_) {  // a log file: one line per tenth, no carriage returns
    const long tenth = total_ > 0 ? done_ * 10 / total_ : 10;
    if (tenth == last_tenth_) return;
    last_tenth_ = tenth;
  }
  const int width = 30;
  const int filled = total_ > 0 ? static_cast<int>(width * std::min(done_, total_) / total_) : width;
  const double elapsed = elapsed_seconds();
  std::string eta = "ETA ?";
  if (done_ > 0 && total_ > 0) eta = "ETA " + format_duration(elapsed * static_cast<double>(total_ - done_) / done_);
  std::fprintf(stderr, terminal_ ? "\r%s [%s%s] %ld/%ld  %s  %s\033[K" : "%s [%s%s] %ld/%ld  %s  %s\n", label_.c_str(),
               std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done_, total_, eta.c_str(),
               extra.c_str());
  std::fflush(stderr);
}

}  // namespace set
