#include "common/paths.h"

#include <stdexcept>

namespace set {

namespace {
std::filesystem::path& root_storage() {
  static std::filesystem::path root = project_root();
  return root;
}
}  // namespace

std::filesystem::path project_root(const std::string& override_root) {
  std::filesystem::path root = override_root.empty() ? std::filesystem::path(SET_SOURCE_ROOT) : std::filesystem::path(override_root);
  if (!std::filesystem::is_directory(root / "configs"))
    throw std::runtime_error("project root " + root.string() + " has no configs/ folder (use --root DIR)");
  return root;
}

void set_default_root(const std::string& root) { root_storage() = project_root(root); }
const std::filesystem::path& default_root() { return root_storage(); }

}  // namespace set
