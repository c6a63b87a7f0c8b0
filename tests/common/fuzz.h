#pragma once
// A seeded fuzzer for the readers: mutations of a shipped file's bytes (flips, insertions,
// deletions, duplicated and cut ranges, junk appended) and of its JSON values (extreme numbers,
// wrong types, deep nesting), each case run in a child process with a time limit, so that a crash
// or a hang is reported with the case's number instead of ending the test run.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

namespace set::test {

// Cases per run: all of them in the release build; a quarter in the sanitizer build, where each
// forked case costs some 20x more and the point is memory errors, not coverage.
inline int fuzz_cases(int cases) {
#if defined(__SANITIZE_ADDRESS__)
  return cases / 4;
#else
  return cases;
#endif
}

class Mutator {
 public:
  explicit Mutator(uint64_t seed) : rng_(seed) {}

  // One to three byte-level mutations of text, at offsets below span (the header of a big file).
  std::string bytes(std::string text, size_t span = SIZE_MAX) {
    for (int n = 1 + below(3); n > 0; --n) {
      const size_t at = text.empty() ? 0 : below(std::min(span, text.size()));
      switch (below(6)) {
        case 0: if (!text.empty()) text[at] = static_cast<char>(text[at] ^ (1 << below(8))); break;
        case 1: text.insert(at, junk(1 + below(16))); break;
        case 2: text.erase(at, 1 + below(64)); break;
        case 3: text.insert(at, text.substr(at, below(256))); break;
        case 4: text.resize(at); break;
        default: text += junk(1 + below(4096)); break;
      }
    }
    return text;
  }

  // The JSON with one value (anywhere in it) replaced by a hostile one.
  nlohmann::json value(nlohmann::json json) {
    nlohmann::json* at = &json;
    for (int depth = 0; depth < 8 && (at->is_object() || at->is_array()) && !at->empty() && below(4) != 0; ++depth) {
      auto it = at->begin();
      std::advance(it, below(at->size()));
      at = &*it;
    }
    static const char* const kHostile[] = {"1e308", "-1e308", "0", "-1", "1e-320", "4294967297", "-9223372036854775809",
                                           "\"\"", "\"x\"", "null", "true", "[]", "{}", "[1, 2, 3]", "{\"t\": 1}"};
    const int pick = below(std::size(kHostile) + 1);
    *at = pick < static_cast<int>(std::size(kHostile)) ? nlohmann::json::parse(kHostile[pick]) : deep(200 + below(100));
    return json;
  }

  int below(size_t n) { return n == 0 ? 0 : static_cast<int>(std::uniform_int_distribution<size_t>(0, n - 1)(rng_)); }

 private:
  std::string junk(size_t n) {
    std::string s(n, '\0');
    for (char& c : s) c = static_cast<char>(below(256));
    return s;
  }
  static nlohmann::json deep(int levels) {
    nlohmann::json j = 1;
    for (int i = 0; i < levels; ++i) j = nlohmann::json::array({j});
    return j;
  }
  std::mt19937_64 rng_;
};

// What a case ended as: "" when it returned (or threw an error the check accepted), else why not.
inline std::string run_case(const std::function<void()>& reader, const std::function<std::string(const std::exception&)>& check,
                            unsigned seconds = 10) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    alarm(seconds);  // a hang ends as SIGALRM
    try {
      reader();
    } catch (const std::exception& e) {
      const std::string bad = check(e);
      if (!bad.empty()) {
        std::fprintf(stderr, "%s\n", bad.c_str());
        _exit(3);
      }
    } catch (...) {
      _exit(4);
    }
    _exit(0);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) != pid) return "could not run the case";
  if (WIFSIGNALED(status))
    return WTERMSIG(status) == SIGALRM ? "hung (over " + std::to_string(seconds) + " s)"
                                       : std::string("crashed: ") + strsignal(WTERMSIG(status));
  if (WEXITSTATUS(status) == 3) return "an unclear error (see stderr)";
  if (WEXITSTATUS(status) == 4) return "threw something that is not a std::exception";
  if (WEXITSTATUS(status) != 0)  // a sanitizer's report ends the process this way
    return "crashed or stopped by a sanitizer (exit code " + std::to_string(WEXITSTATUS(status)) + ")";
  return "";
}

// The check most readers answer to: the error names the file.
inline std::function<std::string(const std::exception&)> names(const std::string& file) {
  return [file](const std::exception& e) {
    return std::string(e.what()).find(file) == std::string::npos ? "error without the file's name: " + std::string(e.what())
                                                                 : "";
  };
}

}  // namespace set::test
