#pragma once
// What a subcommand answers to argv, for the app's tests: "ok", or the message of what it threw
// ("error: " first when it is not a UsageError, which main() answers with exit code 1 instead of 2).
#include <exception>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/commands.h"

namespace set::cli {

inline std::string answer_of(const std::string& name, const std::vector<std::string>& argv) {
  for (const auto& c : app::all_commands()) {
    if (c.name != name) continue;
    try {
      c.run(Args(c.flags, argv));
    } catch (const UsageError& e) {
      return e.what();
    } catch (const std::exception& e) {
      return std::string("error: ") + e.what();
    }
    return "ok";
  }
  return "no subcommand " + name;
}

}  // namespace set::cli
