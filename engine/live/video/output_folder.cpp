#include "engine/live/video/output_folder.h"

#include <unistd.h>

#include <atomic>
#include <ctime>

#include "engine/live/video/mp4_writer.h"

namespace set::video {

OutputFolder::OutputFolder(std::filesystem::path given, std::string temp_prefix, std::string label, std::string files)
    : given_(std::move(given)), temp_prefix_(std::move(temp_prefix)), label_(std::move(label)), files_(std::move(files)) {}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  if (owned_) std::filesystem::remove_all(path_, ec);  // a folder given by the user keeps its files
}

const std::filesystem::path& OutputFolder::path() {
  namespace fs = std::filesystem;
  if (!path_.empty()) return path_;
  std::error_code ec;
  if (!given_.empty()) {
    if (!fs::is_directory(given_, ec) && !fs::create_directories(given_, ec))
      throw VideoError(label_ + " " + given_.string() + " cannot be created: " + ec.message());
    return path_ = given_;
  }
  static std::atomic<int> serial{0};
  const fs::path base = fs::temp_directory_path(ec);
  if (ec) throw VideoError("no temporary folder for " + files_ + ": " + ec.message());
  fs::path dir = base / (temp_prefix_ + "-" + std::to_string(getpid()) + "-" + std::to_string(++serial));
  if (!fs::create_directories(dir, ec))
    throw VideoError(label_ + " " + dir.string() + " cannot be created: " + (ec ? ec.message() : "it exists already"));
  owned_ = true;
  return path_ = dir;
}

std::filesystem::path OutputFolder::stamped_mp4(const std::string& prefix, uint64_t number) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &local);
  return path() / (prefix + "-" + stamp + "-" + std::to_string(number) + ".mp4");
}

}  // namespace set::video
