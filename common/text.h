#pragma once
// Text for messages and flags: joining and splitting lists, times in seconds.
#include <string>
#include <vector>

namespace set {

// "a, b, c" (or with another separator).
std::string join(const std::vector<std::string>& items, const std::string& separator = ", ");
// "a,b,c" -> {"a", "b", "c"}: split at each separator, items as they are. Empty items are kept
// as "" so a caller can refuse them by name.
std::vector<std::string> split(const std::string& text, char separator = ',');
// "a", "a and b", "a, b and c" (last = "and"; "or" for choices).
std::string join_list(const std::vector<std::string>& items, const std::string& last);
// "12.34 s": a time for messages, to the centisecond.
std::string seconds_text(double seconds);
// The name of each row of a table (rows with a .name), in the table's order: the names a flag or
// a config key accepts.
template <typename Table>
std::vector<std::string> names_of(const Table& table) {
  std::vector<std::string> names;
  for (const auto& row : table) names.push_back(row.name);
  return names;
}

}  // namespace set
