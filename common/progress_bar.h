#pragma once
// A progress bar on stderr with a rate and an ETA: "label [#####.....] 12/150  3.1 s each  ETA 7m08s  extra".
// Thread-safe; draws nothing when disabled. Into a log (stderr not a terminal) it writes one line
// per tenth of the way instead of redrawing.
#include <chrono>
#include <mutex>
#include <string>

namespace set {

class ProgressBar {
 public:
  ProgressBar(bool enabled, std::string label, long total);
  ~ProgressBar();  // ends the line
  void advance(long count = 1, const std::string& extra = "");
  void set(long done, const std::string& extra = "");
  double elapsed_seconds() const;

 private:
  void draw_locked(const std::string& extra);

  bool enabled_;
  std::string label_;
  long total_, done_ = 0;
  std::chrono::steady_clock::time_point start_;
  bool terminal_;         // stderr is a terminal: redraw in place; else a line per tenth
  long last_tenth_ = -1;
  std::mutex mutex_;
};

bool stderr_is_terminal();

// "7m08s", "42s", "1h03m".
std::string format_duration(double seconds);

}  // namespace set
