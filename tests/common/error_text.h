#pragma once
// What an operation that should fail said: the message of the E it threw, or `none` when it threw
// nothing (an assertion on the message then fails, showing `none`). Another exception propagates.
#include <string>
#include <utility>

namespace set::test {

template <typename E, typename F>
std::string error_text(F&& f, std::string none = "(nothing thrown)") {
  try {
    std::forward<F>(f)();
  } catch (const E& e) {
    return e.what();
  }
  return none;
}

}  // namespace set::test
