#pragma once
// The one error type of estimator/ file handling: weight files, .npy arrays, datasets, model configs.
// The message always starts with the file (or directory) it is about.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace set {

struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What make returns; a FormatError it throws comes out with the file's name in front.
template <typename Make>
auto naming_file(const std::filesystem::path& file, Make&& make) {
  try {
    return make();
  } catch (const FormatError& e) {
    throw FormatError(file.string() + ": " + e.what());
  }
}

}  // namespace set
