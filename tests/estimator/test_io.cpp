// safetensors and .npy: round trips, and every corruption is a clear FormatError naming the file.
#include <gtest/gtest.h>

#include <limits>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/random.h"
#include "estimator/io/npy.h"
#include "estimator/io/safetensors.h"
#include "tests/common/error_text.h"

namespace fs = std::filesystem;
using namespace set;

namespace {

fs::path temp_path(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("set_est_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

TensorFile sample_tensors() {
  TensorFile t;
  std::vector<float> a(6), b(4);
  for (int i = 0; i < 6; ++i) a[i] = 0.5f * i - 1.f;
  for (int i = 0; i < 4; ++i) b[i] = 10.f + i;
  t.add("layer.weight", {2, 3}, a.data());
  t.add("layer.bias", {4}, b.data());
  t.metadata["config"] = R"({"d": 8})";
  return t;
}

template <typename F>
std::string error_of(F&& f) {
  return test::error_text<FormatError>(std::forward<F>(f), "");
}

}  // namespace

TEST(Safetensors, RoundTripKeepsTensorsShapesAndMetadata) {
  auto file = temp_path("round.safetensors");
  write_safetensors(file, sample_tensors());
  TensorFile t = read_safetensors(file);
  ASSERT_EQ(t.tensors().size(), 2u);
  const float* w = t.data("layer.weight", {2, 3});
  EXPECT_FLOAT_EQ(w[0], -1.f);
  EXPECT_FLOAT_EQ(w[5], 1.5f);
  EXPECT_FLOAT_EQ(t.data("layer.bias", {4})[3], 13.f);
  EXPECT_EQ(t.meta("config"), R"({"d": 8})");
  // Header length is a multiple of 8, so data is aligned (the format's recommendation).
  std::string bytes = slurp(file);
  uint64_t n;
  std::memcpy(&n, bytes.data(), 8);
  EXPECT_EQ(n % 8, 0u);
  EXPECT_EQ(bytes.size(), 8 + n + 10 * sizeof(float));
}

TEST(Safetensors, WrongShapeAndMissingTensorNameTheFileAndTensor) {
  auto file = temp_path("shape.safetensors");
  write_safetensors(file, sample_tensors());
  TensorFile t = read_safetensors(file);
  std::string e1 = error_of([&] { t.data("layer.weight", {3, 2}); });
  EXPECT_NE(e1.find("shape.safetensors"), std::string::npos) << e1;
  EXPECT_NE(e1.find("[2, 3]"), std::string::npos) << e1;
  std::string e2 = error_of([&] { t.data("head.weight", {4}); });
  EXPECT_NE(e2.find("missing tensor 'head.weight'"), std::string::npos) << e2;
  std::string e3 = error_of([&] { t.meta("normalization"); });
  EXPECT_NE(e3.find("normalization"), std::string::npos) << e3;
}

TEST(Safetensors, TruncatedFileIsAClearError) {
  auto file = temp_path("trunc.safetensors");
  write_safetensors(file, sample_tensors());
  std::string bytes = slurp(file);
  spit(file, bytes.substr(0, bytes.size() - 5));
  std::string e = error_of([&] { read_safetensors(file); });
  EXPECT_NE(e.find("trunc.safetensors"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  spit(file, bytes.substr(0, 5));
  EXPECT_NE(error_of([&] { read_safetensors(file); }).find("truncated"), std::string::npos);
  spit(file, bytes.substr(0, 20));  // header cut short
  EXPECT_NE(error_of([&] { read_safetensors(file); }).find("header"), std::string::npos);
}

// Hardening finding 1: a weight file with bytes inserted or appended, or with a NaN weight, loaded.
TEST(Safetensors, InsertedOrAppendedBytesAndNonFiniteWeightsAreRefusedNamingTheFileAndTensor) {
  auto file = temp_path("grown.safetensors");
  write_safetensors(file, sample_tensors());
  const std::string bytes = slurp(file);
  ASSERT_NO_THROW(read_safetensors(file));
  spit(file, bytes + std::string(4096, 'x'));  // junk appended
  std::string e = error_of([&] { read_safetensors(file); });
  EXPECT_NE(e.find("grown.safetensors"), std::string::npos) << e;
  EXPECT_NE(e.find("4096 bytes after the last tensor"), std::string::npos) << e;
  std::string inserted = bytes;
  inserted.insert(inserted.size() - 3, 1, '\x7f');  // one byte inside the data
  spit(file, inserted);
  EXPECT_NE(error_of([&] { read_safetensors(file); }).find("after the last tensor"), std::string::npos);

  TensorFile nan_file;
  const float values[3] = {1.f, std::numeric_limits<float>::quiet_NaN(), 2.f};
  nan_file.add("block.0.weight", {3}, values);
  write_safetensors(file, nan_file);
  e = error_of([&] { read_safetensors(file); });
  EXPECT_NE(e.find("tensor 'block.0.weight' has a non-finite value"), std::string::npos) << e;
  EXPECT_NE(e.find("element 1"), std::string::npos) << e;
  const float inf[1] = {std::numeric_limits<float>::infinity()};
  TensorFile inf_file;
  inf_file.add("w", {1}, inf);
  write_safetensors(file, inf_file);
  EXPECT_NE(error_of([&] { read_safetensors(file); }).find("non-finite"), std::string::npos);
}

TEST(Safetensors, BadHeaderAndWrongDtypeAreClearErrors) {
  auto file = temp_path("bad.safetensors");
  auto with_header = [&](const std::string& json, size_t data_bytes) {
    std::string bytes(8, '\0');
    uint64_t n = json.size();
    std::memcpy(bytes.data(), &n, 8);
    spit(file, bytes + json + std::string(data_bytes, '\0'));
  };
  with_header("{not json", 0);
  EXPECT_NE(error_of([&] { read_safetensors(file); }).find("not valid JSON"), std::string::npos);
  with_header(R"({"w": {"dtype": "F16", "shape": [2], "data_offsets": [0, 4]}})", 4);
  EXPECT_NE(error_of([&] { read_safetensors(file); }).find("only F32"), std::string::npos);
  with_header(R"({"w": {"dtype": "F32", "shape": [3], "data_offsets": [0, 8]}})", 8);
  EXPECT_NE(error_of([&] { read_safetensors(file); }).find("do not match its shape"), std::string::npos);
  with_header(R"({"w": {"dtype": "F32", "shape": [-1], "data_offsets": [0, 8]}})", 8);
  EXPECT_NE(error_of([&] { read_safetensors(file); }).find("bad dimension"), std::string::npos);
  with_header(R"({"a": {"dtype": "F32", "shape": [1], "data_offsets": [4, 8]}})", 8);  // a gap before it
  EXPECT_NE(error_of([&] { read_safetensors(file); }).find("a gap or an overlap"), std::string::npos);
  with_header(R"([1, 2])", 0);
  EXPECT_NE(error_of([&] { read_safetensors(file); }).find("must be an object"), std::string::npos);
  EXPECT_NE(error_of([&] { read_safetensors(temp_path("nonexistent.safetensors")); }).find("cannot open"),
            std::string::npos);
}

TEST(Safetensors, RandomByteFlipsNeverCrashOnlyThrowFormatError) {
  auto file = temp_path("flip.safetensors");
  write_safetensors(file, sample_tensors());
  const std::string bytes = slurp(file);
  Rng rng(7);
  int errors = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::string b = bytes;
    int flips = 1 + rng.index(4);
    for (int k = 0; k < flips; ++k) b[rng.index(static_cast<int>(b.size()))] ^= static_cast<char>(1 + rng.index(255));
    if (trial % 5 == 0) b.resize(rng.index(static_cast<int>(b.size())));
    spit(file, b);
    try {
      TensorFile t = read_safetensors(file);
      for (const auto& v : t.tensors()) ASSERT_LE(v.offset + v.count, t.buffer().size());
    } catch (const FormatError& e) {
      ++errors;
      ASSERT_NE(std::string(e.what()).find("flip.safetensors"), std::string::npos);
    }
  }
  EXPECT_GT(errors, 50);  // most corruptions of the header are detected
}

TEST(Npy, FloatMatrixAndInt64RoundTrip) {
  auto f = temp_path("m.npy");
  std::vector<float> m = {1, 2, 3, 4, 5, 6};
  write_npy(f, m.data(), 2, 3);
  NpyMatrix r = read_npy_matrix(f, 3);
  EXPECT_EQ(r.rows, 2);
  EXPECT_EQ(r.cols, 3);
  EXPECT_EQ(r.values, m);
  // numpy's layout: header padded so data starts at a multiple of 64.
  EXPECT_EQ(slurp(f).size() % 64, (6 * 4) % 64);
  auto g = temp_path("i.npy");
  std::vector<int64_t> v = {0, 17, 1ll << 40};
  write_npy(g, v);
  EXPECT_EQ(read_npy_int64(g), v);
}

TEST(Npy, WrongWidthDtypeRankAndTruncationAreClearErrors) {
  auto f = temp_path("w.npy");
  std::vector<float> m(12, 1.f);
  write_npy(f, m.data(), 3, 4);
  std::string e = error_of([&] { read_npy_matrix(f, 47); });
  EXPECT_NE(e.find("w.npy"), std::string::npos);
  EXPECT_NE(e.find("expected 47"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { read_npy_int64(f); }).find("dtype"), std::string::npos);
  std::string bytes = slurp(f);
  spit(f, bytes.substr(0, bytes.size() - 4));
  EXPECT_NE(error_of([&] { read_npy_matrix(f, 4); }).find("truncated"), std::string::npos);
  spit(f, "garbage that is no npy");
  EXPECT_NE(error_of([&] { read_npy_matrix(f, 4); }).find("bad magic"), std::string::npos);
  auto g = temp_path("v.npy");
  write_npy(g, std::vector<int64_t>{1, 2});
  EXPECT_NE(error_of([&] { read_npy_matrix(g); }).find("dtype"), std::string::npos);
}
