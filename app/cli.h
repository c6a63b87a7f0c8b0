#pragma once
// Flag parsing shared by every subcommand: --key value and --flag, with --help text.
#include <concepts>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace set::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Flag {
  std::string name;        // without dashes
  std::string value_name;  // empty: a switch without a value
  std::string help;
  std::string default_value;
};

class Args {
 public:
  // Throws UsageError on an unknown flag or a missing value. "--help" sets help().
  Args(const std::vector<Flag>& flags, const std::vector<std::string>& argv);
  bool help() const { return help_; }
  bool has(const std::string& name) const;
  std::string str(const std::string& name) const;
  double number(const std::string& name, double lo, double hi) const;
  long long integer(const std::string& name, long long lo, long long hi) const;
  bool on(const std::string& name) const { return has(name); }
  // read(name, field, lo, hi): number() or integer() by the field's type.
  void read(const std::string& name, double& out, double lo, double hi) const { out = number(name, lo, hi); }
  template <std::integral Int>
  void read(const std::string& name, Int& out, long long lo, long long hi) const {
    out = static_cast<Int>(integer(name, lo, hi));
  }

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, Flag> flags_;
  bool help_ = false;
};

// Flags several subcommands share, spelled alike everywhere.
Flag seed_flag(const std::string& help, const std::string& default_value);
Flag threads_flag(const std::string& help, const std::string& default_value);
Flag quiet_flag();

// A subcommand: its name, a line for the overview, the --help text and flags, and what runs it.
struct Command {
  std::string name;
  std::string summary;
  std::string description;
  std::vector<Flag> flags;
  int (*run)(const Args&);
};

std::string usage(const Command& command);

// "a,b,c" -> {"a", "b", "c"}, for list flags; an empty item is a UsageError naming the flag.
std::vector<std::string> split_list(const std::string& text, const std::string& flag);

}  // namespace set::cli
