// Fuzzing the weight and array readers: seeded mutations of a shipped weight file and of a .npy
// array never crash or hang a reader; every refusal is a FormatError naming the file.
#include <gtest/gtest.h>

#include <filesystem>

#include "common/paths.h"
#include "estimator/io/npy.h"
#include "estimator/io/safetensors.h"
#include "estimator/set/set_model.h"
#include "tests/common/fuzz.h"
#include "tests/common/temp_dir.h"

namespace set {
namespace {

namespace fs = std::filesystem;

// Runs `cases` mutations of `original` through `reader` on `file`; failures list the case numbers.
void fuzz_file(const fs::path& file, const std::string& original, int cases, uint64_t seed, size_t span,
               const std::function<void()>& reader) {
  test::Mutator mutate(seed);
  for (int i = 0; i < test::fuzz_cases(cases); ++i) {
    test::write_bytes(file, mutate.bytes(original, span));
    const std::string outcome = test::run_case(
        reader, test::names(file.filename().string()));
    EXPECT_EQ(outcome, "") << "case " << i << " of seed " << seed;
  }
}

TEST(FuzzReaders, MutatedWeightFilesAreRefusedCleanlyOrLoad) {
  test::TempDir dir;
  const fs::path shipped = project_root() / "assets" / "weights" / "set-walk.safetensors";
  const std::string original = test::read_bytes(shipped);
  const fs::path file = dir.path / "set-walk.safetensors";
  fuzz_file(file, original, 300, 20261217, 4096, [&] { load_set_model(file); });  // the header and first tensors
  fuzz_file(file, original, 100, 20261218, SIZE_MAX, [&] { load_set_model(file); });  // anywhere
}

TEST(FuzzReaders, MutatedNpyArraysAreRefusedCleanlyOrRead) {
  test::TempDir dir;
  const fs::path file = dir.path / "obs.npy";
  std::vector<float> values(64 * 47);
  for (size_t i = 0; i < values.size(); ++i) values[i] = 0.01f * static_cast<float>(i % 97);
  write_npy(file, values.data(), 64, 47);
  const std::string matrix = test::read_bytes(file);
  fuzz_file(file, matrix, 300, 7, SIZE_MAX, [&] { read_npy_matrix(file, 47); });
  write_npy(file, std::vector<int64_t>{0, 120, 240, 360});
  const std::string starts = test::read_bytes(file);
  fuzz_file(file, starts, 150, 8, SIZE_MAX, [&] { read_npy_int64(file); });
}

}  // namespace
}  // namespace set
