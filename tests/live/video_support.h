#pragma once
// Helpers for the video tests: temporary folders, running programs, ffprobe, MP4 boxes, frames, PSNR.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "tests/common/temp_dir.h"

namespace set::video::test {

namespace fs = std::filesystem;

using set::test::TempDir;

struct ProcessResult {
  int status = -1;
  std::string output;  // stdout and stderr together
};

inline std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs a shell command line, stdout and stderr captured together.
inline ProcessResult run(const std::string& command) {
  ProcessResult r;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  int status = pclose(p);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline bool have_program(const std::string& name) { return run("command -v " + name + " >/dev/null").status == 0; }

// ffprobe's view of the first video stream, frames counted by decoding.
inline nlohmann::json probe(const fs::path& file) {
  ProcessResult r = run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
              "stream=codec_name,pix_fmt,width,height,nb_read_frames,r_frame_rate,avg_frame_rate,duration "
              "-show_entries format=duration,format_name -of json " +
              quoted(file.string()));
  if (r.status != 0) return {{"error", r.output}};
  return nlohmann::json::parse(r.output);
}

// Top-level MP4 box types in file order (size 1: 64-bit size; size 0: to the end).
inline std::vector<std::string> mp4_boxes(const fs::path& file) {
  std::vector<std::string> types;
  std::ifstream in(file, std::ios::binary);
  in.seekg(0, std::ios::end);
  const uint64_t total = static_cast<uint64_t>(in.tellg());
  uint64_t at = 0;
  while (at + 8 <= total) {
    in.seekg(static_cast<std::streamoff>(at));
    unsigned char h[16];
    in.read(reinterpret_cast<char*>(h), 8);
    uint64_t size = (uint64_t(h[0]) << 24) | (uint64_t(h[1]) << 16) | (uint64_t(h[2]) << 8) | h[3];
    types.emplace_back(reinterpret_cast<char*>(h + 4), 4);
    if (size == 1) {
      in.read(reinterpret_cast<char*>(h + 8), 8);
      size = 0;
      for (int i = 8; i < 16; ++i) size = (size << 8) | h[i];
    } else if (size == 0) {
      size = total - at;
    }
    if (size < 8) break;
    at += size;
  }
  return types;
}

// The first stream of ffprobe's answer is H.264 in yuv420p at width x height.
inline void expect_h264_yuv420p(const nlohmann::json& probe, int width, int height) {
  ASSERT_FALSE(probe.contains("error")) << probe.dump();
  const auto& s = probe["streams"][0];
  EXPECT_EQ(s["codec_name"], "h264");
  EXPECT_EQ(s["pix_fmt"], "yuv420p");
  EXPECT_EQ(s["width"], width);
  EXPECT_EQ(s["height"], height);
}

// +faststart: the index (moov) comes before the data (mdat), so that it plays while it downloads.
inline void expect_index_before_data(const fs::path& file) {
  auto boxes = mp4_boxes(file);
  auto moov = std::find(boxes.begin(), boxes.end(), "moov"), mdat = std::find(boxes.begin(), boxes.end(), "mdat");
  ASSERT_NE(moov, boxes.end());
  ASSERT_NE(mdat, boxes.end());
  EXPECT_LT(moov - boxes.begin(), mdat - boxes.begin()) << "moov must come before mdat (+faststart)";
}

// Frame `index` of the video decoded to RGB, top row first (as a picture is stored).
inline std::vector<unsigned char> decode_frame(const fs::path& file, long index, int width, int height) {
  fs::path raw = file.string() + ".frame.rgb";
  ProcessResult r = run("ffmpeg -v error -y -i " + quoted(file.string()) + " -vf 'select=eq(n\\," + std::to_string(index) +
              ")' -frames:v 1 -f rawvideo -pix_fmt rgb24 " + quoted(raw.string()));
  std::vector<unsigned char> rgb;
  if (r.status != 0) {
    ADD_FAILURE() << r.output;
    return rgb;
  }
  std::ifstream in(raw, std::ios::binary);
  rgb.assign(std::istreambuf_iterator<char>(in), {});
  fs::remove(raw);
  EXPECT_EQ(rgb.size(), static_cast<size_t>(width) * height * 3);
  return rgb;
}

// Bottom-row-first (OpenGL) to top-row-first.
inline std::vector<unsigned char> flipped(const std::vector<unsigned char>& rgb, int width, int height) {
  std::vector<unsigned char> out(rgb.size());
  const size_t row = static_cast<size_t>(width) * 3;
  for (int y = 0; y < height; ++y)
    std::copy(rgb.begin() + y * row, rgb.begin() + (y + 1) * row, out.begin() + (height - 1 - y) * row);
  return out;
}

inline double psnr(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
  if (a.size() != b.size() || a.empty()) return 0;
  double se = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    double d = double(a[i]) - double(b[i]);
    se += d * d;
  }
  double mse = se / a.size();
  return mse == 0 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 / mse);
}

// The set-inspector binary beside this test binary (both in <build>/bin/).
inline fs::path inspector_binary() { return fs::read_symlink("/proc/self/exe").parent_path() / "set-inspector"; }

// A short scenario: running from the start, a command change and a push.
inline std::string short_scenario(double duration = 2.0, uint64_t seed = 3) {
  nlohmann::json j = {{"format", "set-inspector scenario 1"},
                      {"seed", seed},
                      {"duration", duration},
                      {"randomization", true},
                      {"initial", {{"pose", "stand"}, {"state", "locomotion"}}},
                      {"events",
                       {{{"t", 0.0}, {"type", "command"}, {"vx", 0.8}},
                        {{"t", 1.0}, {"type", "push"}, {"dv", 0.5}, {"direction", "left"}}}}};
  return j.dump(2);
}

}  // namespace set::video::test
