#include "app/cli.h"

#include <cmath>
#include <sstream>

#include "common/text.h"

namespace set::cli {

Args::Args(const std::vector<Flag>& flags, const std::vector<std::string>& argv, const std::string& positional) {
  for (const auto& f : flags) {
    flags_[f.name] = f;
    if (!f.default_value.empty()) values_[f.name] = f.default_value;
  }
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) {
      if (positional.empty()) throw UsageError("unexpected argument '" + a + "'");
      positionals_.push_back(a);
      continue;
    }
    std::string name = a.substr(2), value;
    auto eq = name.find('=');
    bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    auto it = flags_.find(name);
    if (it == flags_.end()) throw UsageError("unknown flag --" + name + " (see --help)");
    if (!given_.insert(name).second) throw UsageError("flag --" + name + " is given twice");
    if (it->second.value_name.empty()) {
      if (inline_value) throw UsageError("flag --" + name + " takes no value");
      values_[name] = "1";
    } else {
      if (!inline_value) {
        if (i + 1 >= argv.size()) throw UsageError("flag --" + name + " needs a value " + it->second.value_name);
        value = argv[++i];
      }
      values_[name] = value;
    }
  }
}

bool Args::has(const std::string& name) const { return values_.count(name) > 0; }

void Args::refuse_given(const std::vector<std::string>& names, const std::string& why) const {
  for (const auto& name : names)
    if (given(name)) throw UsageError("--" + name + " has no effect " + why);
}

std::string Args::str(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::string() : it->second;
}

double Args::number(const std::string& name, double lo, double hi) const {
  std::string s = str(name);
  size_t used = 0;
  double x = 0;
  try {
    x = std::stod(s, &used);
  } catch (...) {
    used = 0;
  }
  if (used == 0 || used != s.size() || !std::isfinite(x))
    throw UsageError("--" + name + " expects a number, got '" + s + "'");
  if (x < lo || x > hi) {
    std::ostringstream m;
    m << "--" << name << " = " << s << " is outside [" << lo << ", " << hi << "]";
    throw UsageError(m.str());
  }
  return x;
}

long long Args::integer(const std::string& name, long long lo, long long hi) const {
  std::string s = str(name);
  size_t used = 0;
  long long x = 0;
  try {
    x = std::stoll(s, &used);
  } catch (...) {
    used = 0;
  }
  if (used == 0 || used != s.size()) throw UsageError("--" + name + " expects an integer, got '" + s + "'");
  if (x < lo || x > hi)
    throw UsageError("--" + name + " = " + s + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

Flag seed_flag(const std::string& help, const std::string& default_value) { return {"seed", "S", help, default_value}; }

Flag threads_flag(const std::string& help, const std::string& default_value) {
  return {"threads", "N", help, default_value};
}

Flag quiet_flag() { return {"quiet", "", "no progress bar", ""}; }

std::string usage(const Command& command) {
  std::ostringstream out;
  out << "usage: set-inspector " << command.name << " [flags]" << (command.positional.empty() ? "" : " " + command.positional)
      << "\n\n" << command.description << "\n\nflags:\n";
  for (const auto& f : command.flags) {
    std::string left = "  --" + f.name + (f.value_name.empty() ? "" : " " + f.value_name);
    out << left << std::string(left.size() < 28 ? 28 - left.size() : 1, ' ') << f.help;
    if (!f.default_value.empty()) out << " (default " << f.default_value << ")";
    out << "\n";
  }
  out << "  --help                    this text\n";
  return out.str();
}

std::optional<std::string> take_root_flag(std::vector<std::string>& argv) {
  std::optional<std::string> root;
  while (!argv.empty() && (argv[0] == "--root" || argv[0].rfind("--root=", 0) == 0)) {
    if (root) throw UsageError("--root is given twice");
    if (argv[0] == "--root") {
      if (argv.size() < 2) throw UsageError("--root needs a value DIR");
      root = argv[1];
      argv.erase(argv.begin(), argv.begin() + 2);
    } else {
      root = argv[0].substr(7);
      argv.erase(argv.begin());
    }
    if (root->empty()) throw UsageError("--root needs a value DIR");
  }
  return root;
}

std::vector<std::string> split_list(const std::string& text, const std::string& flag) {
  std::vector<std::string> items = split(text);
  for (const auto& item : items)
    if (item.empty()) throw UsageError(flag + ": empty item in '" + text + "'");
  return items;
}

}  // namespace set::cli
