#pragma once
// A learned estimator run in the loop from a weight file anywhere on disk (a study's own weights,
// not assets/weights/): the estimator name "weights-<kind>:<file>", for any kind made from weights
// (set, set-tf, mlp, ...). The first call for a kind registers "weights-<kind>" in the estimator
// registry, made from the file as <kind> is made from its shipped file.
#include <filesystem>
#include <string>

namespace set {

// Throws std::invalid_argument for a kind that is not made from weights.
std::string weight_file_estimator(const std::string& kind, const std::filesystem::path& file);

}  // namespace set
