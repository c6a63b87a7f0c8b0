#pragma once
// Flag parsing shared by every subcommand: --key value and --flag, with --help text.
#include <concepts>
#include <map>
#include <optional>
#include <set>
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
  // Throws UsageError on an unknown flag or a missing value. "--help" sets help(). Arguments that
  // are not flags are refused, or kept in positionals() when the command names them (positional).
  Args(const std::vector<Flag>& flags, const std::vector<std::string>& argv, const std::string& positional = "");
  const std::vector<std::string>& positionals() const { return positionals_; }
  bool help() const { return help_; }
  bool has(const std::string& name) const;
  std::string str(const std::string& name) const;
  double number(const std::string& name, double lo, double hi) const;
  long long integer(const std::string& name, long long lo, long long hi) const;
  bool on(const std::string& name) const { return has(name); }
  bool given(const std::string& name) const { return given_.count(name) > 0; }  // on the command line
  // A flag that this use of the subcommand does not read is refused, not silently ignored:
  // throws UsageError "--NAME has no effect WHY" for the first of names given.
  void refuse_given(const std::vector<std::string>& names, const std::string& why) const;
  // read(name, field, lo, hi): number() or integer() by the field's type.
  void read(const std::string& name, double& out, double lo, double hi) const { out = number(name, lo, hi); }
  template <std::integral Int>
  void read(const std::string& name, Int& out, long long lo, long long hi) const {
    out = static_cast<Int>(integer(name, lo, hi));
  }

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, Flag> flags_;
  std::set<std::string> given_;
  std::vector<std::string> positionals_;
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
  std::string positional = "";  // what its arguments after the flags are ("PART..."), "" if none
};

std::string usage(const Command& command);

// Takes the global "--root DIR" (or --root=DIR) from the front of argv; throws UsageError when it
// lacks its value or is given twice.
std::optional<std::string> take_root_flag(std::vector<std::string>& argv);

// "a,b,c" -> {"a", "b", "c"}, for list flags; an empty item is a UsageError naming the flag.
std::vector<std::string> split_list(const std::string& text, const std::string& flag);

}  // namespace set::cli
