#pragma once
// The command line of the hand-run benchmarks.
#include <cstdio>
#include <cstdlib>
#include <string>

namespace set::bench {

// The value after the flag argv[i], i moved onto it; when there is none, "<prefix><flag> needs a
// value" on stderr and exit code 2.
inline std::string flag_value(int argc, char** argv, int& i, const char* prefix) {
  if (i + 1 >= argc) {
    std::fprintf(stderr, "%s%s needs a value\n", prefix, argv[i]);
    std::exit(2);
  }
  return argv[++i];
}

}  // namespace set::bench
