#pragma once
// How the scaling and exposure tables write their numbers: fixed-point in the markdown, nine
// significant digits in the CSV, each target of o' with its unit; the pooled RMSE and tick count
// of some records; a table file written whole.
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/lab/evaluation/trial_log.h"

namespace set::study_text {

inline const char* const kUnits[4] = {"m", "m/s", "m/s", "m/s"};  // of h, vx, vy, vz

inline std::string fixed(double v, const char* format = "%.4f") {
  char text[48];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

inline std::string csv_number(double v) {
  char text[48];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

inline int64_t ticks_of(const std::vector<SquaredErrors>& records) {
  int64_t ticks = 0;
  for (const auto& r : records) ticks += r.ticks;
  return ticks;
}

inline std::array<double, 4> rmse_of(const std::vector<SquaredErrors>& records) {
  SquaredErrors all;
  for (const auto& r : records) all.add(r);
  return all.rmse();
}

// Throws std::runtime_error naming the file when it cannot be written.
inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream f(file);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace set::study_text
