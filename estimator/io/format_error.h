#pragma once
// The one error type of estimator/ file handling: weight files, .npy arrays, datasets, model configs.
// The message always starts with the file (or directory) it is about.
#include <stdexcept>
#include <string>

namespace set {

struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace set
