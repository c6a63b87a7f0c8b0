#pragma once
// One function per subcommand, one file each (app/<name>.cpp). argv excludes the subcommand.
#include <string>
#include <vector>

namespace set::app {

using Argv = std::vector<std::string>;
int serve(const Argv& argv);
int demo(const Argv& argv);
int collect(const Argv& argv);
int train(const Argv& argv);
int eval(const Argv& argv);
int record(const Argv& argv);
int tune(const Argv& argv);

}  // namespace set::app
