#include "engine/live/video/output_folder.h"

#include <unistd.h>

#include <atomic>

#include "engine/live/video/mp4_writer.h"

namespace set::video {

OutputFolder make_output_folder(const std::filesystem::path& given, const std::string& temp_prefix,
                                const std::string& label, const std::string& files) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!given.empty()) {
    if (!fs::is_directory(given, ec) && !fs::create_directories(given, ec))
      throw VideoError(label + " " + given.string() + " cannot be created: " + ec.message());
    return {given, false};
  }
  static std::atomic<int> serial{0};
  const fs::path base = fs::temp_directory_path(ec);
  if (ec) throw VideoError("no temporary folder for " + files + ": " + ec.message());
  fs::path dir = base / (temp_prefix + "-" + std::to_string(getpid()) + "-" + std::to_string(++serial));
  if (!fs::create_directories(dir, ec))
    throw VideoError(label + " " + dir.string() + " cannot be created: " + (ec ? ec.message() : "it exists already"));
  return {dir, true};
}

}  // namespace set::video
