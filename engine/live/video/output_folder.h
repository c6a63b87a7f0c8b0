#pragma once
// Where live recordings or saved clips go, made on first use: the folder the user gave (created if
// missing, and kept), or a fresh temporary folder this object owns and removes, with what is in
// it, when it goes. Not thread-safe: its owner's lock guards it.
#include <cstdint>
#include <filesystem>
#include <string>

namespace set::video {

class OutputFolder {
 public:
  // given: the user's folder, or empty for a temporary one named temp_prefix-PID-N. label and
  // files name it in errors: "<label> PATH cannot be created: why", "no temporary folder for <files>".
  OutputFolder(std::filesystem::path given, std::string temp_prefix, std::string label, std::string files);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // Makes the folder on the first call. Throws VideoError.
  const std::filesystem::path& path();
  const std::filesystem::path& made() const { return path_; }  // "" until path() made it
  bool owned() const { return owned_; }                        // a temporary folder: files in it are ours
  // path() / "<prefix>-YYYYmmdd-HHMMSS-<number>.mp4", stamped with the local wall-clock time: a
  // folder the user gave collects files across runs. Makes the folder as path() does.
  std::filesystem::path stamped_mp4(const std::string& prefix, uint64_t number);

 private:
  std::filesystem::path given_, path_;
  std::string temp_prefix_, label_, files_;
  bool owned_ = false;
};

}  // namespace set::video
