#include "common/output_path.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace set {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void refuse(const fs::path& out, const std::string& why) {
  throw OutputPathError("cannot write '" + out.string() + "': " + why);
}

void check_writable_folder(const fs::path& out, const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) refuse(out, "folder '" + dir.string() + "' does not exist");
  if (access(dir.c_str(), W_OK | X_OK) != 0) refuse(out, "folder '" + dir.string() + "': " + std::strerror(errno));
}

fs::path folder_of(const fs::path& out) { return out.parent_path().empty() ? fs::path(".") : out.parent_path(); }

}  // namespace

void check_output_file(const fs::path& out) {
  if (out.empty() || out.filename().empty() || out.filename() == "." || out.filename() == "..")
    throw OutputPathError("output '" + out.string() + "' does not name a file");
  std::error_code ec;
  if (fs::is_directory(out, ec)) refuse(out, "it is a folder, not a file");
  check_writable_folder(out, folder_of(out));
  if (fs::exists(out, ec) && access(out.c_str(), W_OK) != 0) refuse(out, std::strerror(errno));
}

void check_output_folder(const fs::path& out) {
  if (out.empty()) throw OutputPathError("the output folder is empty");
  std::error_code ec;
  if (fs::exists(out, ec)) {
    if (!fs::is_directory(out, ec)) refuse(out, "it exists and is not a folder");
    check_writable_folder(out, out);
    return;
  }
  const fs::path trimmed = out.filename().empty() ? out.parent_path() : out;  // "dir/" names dir
  check_writable_folder(out, folder_of(trimmed));
}

}  // namespace set
