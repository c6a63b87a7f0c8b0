#pragma once
// Outputs are checked before long work starts: a file or folder that cannot be written is refused
// at once, naming it and why, and a missing parent folder is refused, never created.
#include <filesystem>
#include <stdexcept>

namespace set {

struct OutputPathError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// out names a file (not a folder) whose folder exists and is writable; an existing file there
// must be writable. Throws OutputPathError ("cannot write 'OUT': ...").
void check_output_file(const std::filesystem::path& out);
// out is an existing writable folder, or a new one whose parent folder exists and is writable.
void check_output_folder(const std::filesystem::path& out);

}  // namespace set
