// set-inspector: one binary, one subcommand per job (app/<name>.cpp).
#include <cstring>
#include <iostream>
#include <string>

#include "app/cli.h"
#include "app/commands.h"
#include "common/paths.h"

namespace {

struct Subcommand {
  const char* name;
  const char* summary;
  int (*run)(const set::app::Argv&);  // nullptr: not built yet
};

const Subcommand kSubcommands[] = {
    {"serve", "Start the web inspector: live sim, video, plots, controls.", set::app::serve},
    {"demo", "Run a headless demo episode and print live telemetry.", set::app::demo},
    {"collect", "Roll out the policy with truth driving and write a dataset.", set::app::collect},
    {"train", "Train an estimator (set, set-tf, mlp) on datasets and write weights.", set::app::train},
    {"eval", "Run an evaluation suite: the Policy I (locomotion) or Policy II (skills) table.", set::app::eval},
    {"record", "Render a scenario headless to an MP4 video.", set::app::record},
    {"tune", "Tune a skill's keyframes offline (cross-entropy method).", set::app::tune},
};

void print_overview() {
  std::cout << "usage: set-inspector [--root DIR] SUBCOMMAND [flags]\n\n"
               "Simulates a CyberDog2-class quadruped, runs a locomotion-and-jumping policy on it and\n"
               "estimates body height and velocity with the State Estimation Transformer.\n\nsubcommands:\n";
  for (const auto& s : kSubcommands)
    std::cout << "  " << s.name << std::string(10 - std::strlen(s.name), ' ') << s.summary
              << (s.run ? "" : " [not built yet]") << "\n";
  std::cout << "\nglobal flags:\n  --root DIR  project root with assets/, configs/, web/static/ "
               "(default: the source tree this binary was built from)\n"
               "\nRun 'set-inspector SUBCOMMAND --help' for a subcommand's flags.\n";
}

}  // namespace

int main(int argc, char** argv) {
  set::app::Argv args(argv + 1, argv + argc);
  try {
    if (args.size() >= 2 && args[0] == "--root") {
      set::set_default_root(args[1]);
      args.erase(args.begin(), args.begin() + 2);
    }
  } catch (const std::exception& e) {
    std::cerr << "set-inspector: " << e.what() << "\n";
    return 2;
  }
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_overview();
    return args.empty() ? 2 : 0;
  }
  for (const auto& s : kSubcommands) {
    if (args[0] != s.name) continue;
    set::app::Argv rest(args.begin() + 1, args.end());
    if (!s.run) {
      bool help = !rest.empty() && (rest[0] == "--help" || rest[0] == "-h");
      std::cout << "usage: set-inspector " << s.name << " [flags]\n\n" << s.summary << "\n\n";
      std::cout << "'" << s.name << "' is not built yet in this version.\n";
      return help ? 0 : 2;
    }
    try {
      return s.run(rest);
    } catch (const set::cli::UsageError& e) {
      std::cerr << "set-inspector " << s.name << ": " << e.what() << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "set-inspector " << s.name << ": " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "set-inspector: unknown subcommand '" << args[0] << "' (see --help)\n";
  return 2;
}
