#pragma once
// How the scaling and exposure tables write their numbers: fixed-point in the markdown, nine
// significant digits in the CSV, and each target of o' with its unit.
#include <cstdio>
#include <string>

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

}  // namespace set::study_text
