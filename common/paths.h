#pragma once
#include <filesystem>
#include <string>

namespace set {

// The project root holding assets/, configs/ and web/static/: --root if given, else the
// source root compiled in. Throws std::runtime_error if the folder lacks configs/.
std::filesystem::path project_root(const std::string& override_root = "");
// Sets the root used by default_root() for the rest of the process (from --root).
void set_default_root(const std::string& root);
const std::filesystem::path& default_root();

}  // namespace set
