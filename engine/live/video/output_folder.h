#pragma once
// Where a live recording or a saved clip goes: the folder the user gave (created if missing, and
// kept), or a fresh temporary folder this process owns (removed with its owner).
#include <filesystem>
#include <string>

namespace set::video {

struct OutputFolder {
  std::filesystem::path path;
  bool owned = false;  // a temporary folder made here: remove it when done
};

// given: the user's folder, or empty for a temporary one named temp_prefix-PID-N. Errors
// (VideoError) say "<label> PATH cannot be created: why" or "no temporary folder for <files>".
OutputFolder make_output_folder(const std::filesystem::path& given, const std::string& temp_prefix,
                                const std::string& label, const std::string& files);

}  // namespace set::video
