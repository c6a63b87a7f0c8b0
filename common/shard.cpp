#include "common/shard.h"

#include <stdexcept>

namespace set {

std::vector<int> Shard::items(int n) const {
  std::vector<int> mine;
  for (int i = index; i < n; i += count) mine.push_back(i);
  return mine;
}

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto number = [&](const std::string& part) {
    if (part.empty() || part.size() > 6 || part.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument("shard '" + text + "': expected I/N, e.g. 0/4 for the first of four");
    return std::stoi(part);
  };
  if (slash == std::string::npos)
    throw std::invalid_argument("shard '" + text + "': expected I/N, e.g. 0/4 for the first of four");
  Shard s{number(text.substr(0, slash)), number(text.substr(slash + 1))};
  if (s.count < 1 || s.count > 100000) throw std::invalid_argument("shard '" + text + "': N must be in 1..100000");
  if (s.index >= s.count) throw std::invalid_argument("shard '" + text + "': I must be below N (shards count from 0)");
  return s;
}

}  // namespace set
