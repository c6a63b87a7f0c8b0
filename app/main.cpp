// set-inspector: one binary, one subcommand per job (app/<name>.cpp).
#include <iostream>
#include <string>

#include "app/cli.h"
#include "app/commands.h"
#include "common/paths.h"
#include "estimator/torch/torch_estimator.h"

namespace {

void print_overview(const std::vector<set::cli::Command>& commands) {
  std::cout << "usage: set-inspector [--root DIR] SUBCOMMAND [flags]\n\n"
               "Simulates a CyberDog2-class quadruped, runs a locomotion-and-jumping policy on it and\n"
               "estimates body height and velocity with the State Estimation Transformer.\n\nsubcommands:\n";
  for (const auto& c : commands)
    std::cout << "  " << c.name << std::string(10 - c.name.size(), ' ') << c.summary << "\n";
  std::cout << "\nglobal flags:\n  --root DIR  project root with assets/, configs/, web/static/ "
               "(default: the source tree this binary was built from)\n"
               "\nRun 'set-inspector SUBCOMMAND --help' for a subcommand's flags.\n";
}

}  // namespace

int main(int argc, char** argv) {
  set::register_torch_estimator_kind();  // torch:MODULE.pt, beside the built-in kinds
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (auto root = set::cli::take_root_flag(args)) set::set_default_root(*root);
  } catch (const std::exception& e) {
    std::cerr << "set-inspector: " << e.what() << "\n";
    return 2;
  }
  const std::vector<set::cli::Command> commands = set::app::all_commands();
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_overview(commands);
    return args.empty() ? 2 : 0;
  }
  for (const auto& c : commands) {
    if (args[0] != c.name) continue;
    try {
      const set::cli::Args parsed(c.flags, std::vector<std::string>(args.begin() + 1, args.end()), c.positional);
      if (parsed.help()) {
        std::cout << set::cli::usage(c);
        return 0;
      }
      return c.run(parsed);
    } catch (const set::cli::UsageError& e) {
      std::cerr << "set-inspector " << c.name << ": " << e.what() << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "set-inspector " << c.name << ": " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "set-inspector: unknown subcommand '" << args[0] << "' (see --help)\n";
  return 2;
}
